# Pagmo::pagmo directly too: one test compares the asks with pagmo's own evolve.
crawler_test(peers_pagmo_ask_tell_test SOURCES pagmo_ask_tell_test.cpp LIBS crawler_peers Pagmo::pagmo)
