# crawler_peers: ask/tell over pagmo2's CMA-ES and xNES (the peers the learners are compared
# with). Depends on no other module: Eigen and pagmo only, pagmo kept out of the header.
crawler_add_library(peers pagmo_ask_tell.cpp)
target_link_libraries(crawler_peers PUBLIC Eigen3::Eigen PRIVATE Pagmo::pagmo)
