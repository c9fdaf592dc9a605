# crawler_peers: ask/tell over pagmo2's CMA-ES and xNES (the peers the learners are compared
# with). Depends on no other module: Eigen and pagmo only, pagmo kept out of the header.
# Our code copies and destroys pagmo's Eigen members inline, so Eigen must allocate here as in
# libpagmo: with 16-byte alignment and malloc (the default on x86-64; the sanitizer builds force
# it, see the top CMakeLists.txt). Flags that raise Eigen's alignment (-mavx, -march=native)
# would mismatch Debian's libpagmo.
crawler_add_library(peers pagmo_ask_tell.cpp)
target_link_libraries(crawler_peers PUBLIC Eigen3::Eigen PRIVATE Pagmo::pagmo)
