# A program outside the tree that uses the installed package, as a user would:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build && build/consumer
# CONSUMER_COMPONENTS=learn asks the package for that component only (run.sh builds it on a view
# of the machine where only Eigen is found, with -DCMAKE_CXX_STANDARD=14: the targets require
# C++17 themselves); the CMA-ES part is compiled only when peers is asked for (or everything is).
cmake_minimum_required(VERSION 3.20)
project(crawler_consumer LANGUAGES CXX)
if(CONSUMER_COMPONENTS)
  find_package(crawler 0.1 REQUIRED COMPONENTS ${CONSUMER_COMPONENTS})
else()
  find_package(crawler 0.1 REQUIRED)
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE crawler::learn)
if(NOT CONSUMER_COMPONENTS OR "peers" IN_LIST CONSUMER_COMPONENTS)
  target_link_libraries(consumer PRIVATE crawler::peers)
  target_compile_definitions(consumer PRIVATE CONSUMER_PEERS)
endif()
if(TARGET crawler::env)  # the package was built with the Bullet env (CRAWLER_BUILD_SIM)
  target_link_libraries(consumer PRIVATE crawler::env crawler::io)
  target_compile_definitions(consumer PRIVATE CONSUMER_URDF="${crawler_DATA_DIR}/robots/crawler.urdf")
endif()
