# A program outside the tree that uses the installed package, as a user would:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build && build/consumer
cmake_minimum_required(VERSION 3.20)
project(crawler_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(crawler 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE crawler::learn crawler::peers)
if(TARGET crawler::env)  # the package was built with the Bullet env (CRAWLER_BUILD_SIM)
  target_link_libraries(consumer PRIVATE crawler::env crawler::io)
  target_compile_definitions(consumer PRIVATE CONSUMER_URDF="${crawler_DATA_DIR}/robots/crawler.urdf")
endif()
