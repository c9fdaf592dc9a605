#!/usr/bin/env bash
# The installed package, as a user gets it (ctest: install_test):
#  1. `cmake --install BUILD --prefix WORK/prefix`: headers, libraries, program, robots, assets,
#     crawlerConfig.cmake; a few files are checked;
#  2. tests/install/consumer configured with find_package(crawler) against that prefix only,
#     built, and run (GA-IS on the toy env and on robots/crawler.urdf, CMA-ES via crawler::peers);
#  3. the installed program from another folder finds its robots and presets (share/crawler);
#  3b. components: the consumer with COMPONENTS learn, as C++14, on a view of the machine where
#     only Eigen is found (CMAKE_DISABLE_FIND_PACKAGE_ for every other package crawler uses, no
#     pkg-config): the config must not look for them, the compiler must read no header of theirs
#     (its dependency file) and the link line must name no library of theirs (the shared
#     libraries resolve TBB and pagmo themselves); C++17 comes with the targets; an unknown
#     component fails naming it;
#  4. unless CORE=0: the core alone (-DCRAWLER_BUILD_SIM=OFF ...: Eigen only) configured, built,
#     installed and used by the same consumer (toy run only); a component it lacks is named.
#  And, when PYTHON is given, the installed Python module imports, finds its data folder
#  (crawler.DATA_DIR = share/crawler) and steps the installed robot named by a relative path.
# Usage: run.sh SOURCE_DIR BUILD_DIR WORK_DIR [PYTHON]
set -euo pipefail
src=$1 build=$2 work=$3 python=${4:-}
rm -rf "$work" && mkdir -p "$work"
prefix=$work/prefix
step() { echo "install_test: $*"; }

step "install $build -> $prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
for f in include/crawler/learn/learner.hpp include/crawler/env/crawler_env.hpp \
         include/crawler/io/policy_file.hpp lib/libcrawler_learn.so bin/crawler \
         share/crawler/robots/crawler.urdf share/crawler/assets/experiments/quick.json \
         lib/cmake/crawler/crawlerConfig.cmake lib/cmake/crawler/crawlerConfigVersion.cmake; do
  [ -e "$prefix/$f" ] || { echo "install_test: $prefix/$f was not installed" >&2; exit 1; }
done

consumer() {  # consumer PREFIX DIR [CMAKE ARGS...]: configure, build and run the consumer against PREFIX
  cmake -S "$src/tests/install/consumer" -B "$2" -DCMAKE_PREFIX_PATH="$1" -DCMAKE_BUILD_TYPE=Release "${@:3}" > "$2.log" 2>&1 ||
    { cat "$2.log"; exit 1; }
  cmake --build "$2" -j2 >> "$2.log" || { cat "$2.log"; exit 1; }
  (cd "$2" && ./consumer)
}
step "consumer against the full package"
consumer "$prefix" "$work/consumer"

step "installed program from another folder"
mkdir -p "$work/elsewhere"
(cd "$work/elsewhere" &&
  "$prefix/bin/crawler" inspect robots/crawler.urdf > inspect.txt &&
  "$prefix/bin/crawler" train --urdf robots/crawler.urdf --steps 600 --eval-every 600 --quiet --out run &&
  "$prefix/bin/crawler" eval --policy run/policy.json --episodes 2 > eval.txt)
grep -q "robot crawler" "$work/elsewhere/inspect.txt"
grep -q "share/crawler/robots/crawler.urdf" "$work/elsewhere/run/policy.json"

step "consumer of the component learn, C++14, where only Eigen is found"
only_eigen=()
for p in TBB Pagmo Boost urdfdom tinyxml2 assimp nlohmann_json GIF Threads MPI pybind11 Python PkgConfig; do
  only_eigen+=("-DCMAKE_DISABLE_FIND_PACKAGE_$p=ON")
done
PKG_CONFIG_LIBDIR=/nonexistent consumer "$prefix" "$work/learn-consumer" "-DCONSUMER_COMPONENTS=learn" \
  -DCMAKE_CXX_STANDARD=14 -DCMAKE_CXX_EXTENSIONS=OFF "${only_eigen[@]}"
dir=$work/learn-consumer/CMakeFiles/consumer.dir
grep -q -- "-std=c++17" "$dir/flags.make" ||
  { echo "install_test: the C++14 consumer was not compiled as C++17" >&2; exit 1; }
if grep -q "CONSUMER_URDF\|CONSUMER_PEERS" "$dir/flags.make"; then
  echo "install_test: COMPONENTS learn loaded crawler::env or asked for crawler::peers" >&2; exit 1
fi
# What only Eigen's -dev package may provide: no header of another package read, no library of
# another package on the link line (its run-time .so files are the shared libraries' business).
if grep -E "/(tbb|oneapi|pagmo|boost|bullet|urdf[a-z_]*|tinyxml2|assimp|nlohmann|GL|png)[/.]" "$dir/main.cpp.o.d"; then
  echo "install_test: the learn consumer read the headers above (only Eigen's may be needed)" >&2; exit 1
fi
if grep -E -- "-l(tbb|pagmo|Bullet|urdf|assimp|OSMesa|png)|lib(tbb|pagmo|boost|Bullet|urdf|assimp|OSMesa|png)[^ ]*\.(so|a)" "$dir/link.txt"; then
  echo "install_test: the learn consumer links the libraries above (only crawler's own may be needed)" >&2; exit 1
fi
not_found() {  # not_found PREFIX COMPONENTS WORDS: configuring fails and says WORDS
  if cmake -S "$src/tests/install/consumer" -B "$work/bad-consumer" -DCMAKE_PREFIX_PATH="$1" \
       "-DCONSUMER_COMPONENTS=$2" > "$work/bad-consumer.log" 2>&1; then
    echo "install_test: COMPONENTS $2 configured" >&2; exit 1
  fi
  grep -q "$3" "$work/bad-consumer.log" || { cat "$work/bad-consumer.log"; exit 1; }
  rm -rf "$work/bad-consumer"
}
not_found "$prefix" "learn;bogus" "unknown component 'bogus'"

if [ -n "$python" ]; then
  step "installed Python module"
  (cd "$work/elsewhere" && PYTHONPATH="$prefix/lib/python3/dist-packages" "$python" -c "
import crawler, os
assert os.path.dirname(crawler.__file__).startswith('$prefix'), crawler.__file__
assert crawler.DATA_DIR == os.path.normpath('$prefix/share/crawler'), crawler.DATA_DIR
e = crawler.CrawlerEnv('robots/crawler.urdf')  # relative: found in DATA_DIR, as the program finds it
assert e.urdf == '$prefix/share/crawler/robots/crawler.urdf', e.urdf
e.reset(seed=0)
print('installed module: reward', e.step(e.action_space.high)[1])")
fi

if [ "${CORE:-1}" = 1 ]; then
  step "core only (Eigen): configure, build, install"
  cmake -S "$src" -B "$work/core-build" -DCMAKE_BUILD_TYPE=Release -DCRAWLER_WERROR=ON \
    -DCRAWLER_BUILD_SIM=OFF -DCRAWLER_BUILD_RENDER=OFF -DCRAWLER_BUILD_APP=OFF \
    -DCRAWLER_BUILD_TESTS=OFF -DCRAWLER_BUILD_BENCH=OFF -DCRAWLER_BUILD_PYTHON=OFF > "$work/core-configure.log"
  cmake --build "$work/core-build" -j2 > "$work/core-build.log" || { cat "$work/core-build.log"; exit 1; }
  cmake --install "$work/core-build" --prefix "$work/core-prefix" > /dev/null
  for f in lib/libcrawler_sim.so lib/libcrawler_env.so include/crawler/env/crawler_env.hpp bin/crawler; do
    if [ -e "$work/core-prefix/$f" ]; then echo "install_test: the core build installed $f" >&2; exit 1; fi
  done
  [ -e "$work/core-prefix/include/crawler/env/env.hpp" ] || { echo "install_test: the core build lacks env/env.hpp" >&2; exit 1; }
  step "consumer against the core package"
  consumer "$work/core-prefix" "$work/core-consumer"
  not_found "$work/core-prefix" "learn;env" "the component 'env' is not in this build"
fi
step "ok"
