# libFuzzer target for the URDF loader (CRAWLER_FUZZ=ON with clang; see run.sh). The whole build
# is compiled with -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt), so
# crawler_robot carries coverage; this program adds libFuzzer's main.
add_executable(urdf_fuzzer urdf_fuzzer.cpp)
target_link_libraries(urdf_fuzzer PRIVATE crawler_robot)
target_compile_definitions(urdf_fuzzer PRIVATE CRAWLER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(urdf_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(urdf_fuzzer PRIVATE -fsanitize=fuzzer)
crawler_warnings(urdf_fuzzer)
