#!/usr/bin/env bash
# tests/fuzz/run.sh SECONDS [BUILD_DIR]
# Builds the URDF loader's libFuzzer target with clang (ASan + UBSan; static libraries: one
# instrumented program) in its own build folder
# (default build-fuzz) and fuzzes for SECONDS, seeded from robots/ and tests/robot/bad/.
# Exits non-zero when libFuzzer finds a crash, a sanitizer report, a leak or a hang; the
# reproducer is then in BUILD_DIR/fuzz-artifacts/. The corpus it grows is kept in
# BUILD_DIR/fuzz-corpus/ and reused by the next run.
set -euo pipefail
seconds=${1:?usage: tests/fuzz/run.sh SECONDS [BUILD_DIR]}
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${2:-$root/build-fuzz}
mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCRAWLER_FUZZ=ON -DCRAWLER_WERROR=ON -DCRAWLER_BUILD_BENCH=OFF -DBUILD_SHARED_LIBS=OFF > "$build/configure.log" 2>&1 ||
  { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j2 --target urdf_fuzzer
seeds=$build/fuzz-seeds
mkdir -p "$seeds" "$build/fuzz-corpus" "$build/fuzz-artifacts"
cp "$root"/robots/*.urdf "$root"/tests/robot/bad/*.urdf "$seeds/"
echo "fuzz: urdf_fuzzer for ${seconds}s"
# third-party leaks (assimp on a corrupt mesh) are not findings: tests/sanitizer/lsan.supp
export LSAN_OPTIONS="suppressions=$root/tests/sanitizer/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
# -timeout: one input running longer than this is a hang; -rss_limit_mb: memory blow-up.
"$build/tests/fuzz/urdf_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -max_len=16384 -dict="$root/tests/fuzz/urdf.dict" -print_final_stats=1 \
  -artifact_prefix="$build/fuzz-artifacts/" "$build/fuzz-corpus" "$seeds"
