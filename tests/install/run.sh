#!/usr/bin/env bash
# The installed package, as a user gets it (ctest: install_test):
#  1. `cmake --install BUILD --prefix WORK/prefix`: headers, libraries, program, robots, assets,
#     crawlerConfig.cmake; a few files are checked;
#  2. tests/install/consumer configured with find_package(crawler) against that prefix only,
#     built, and run (GA-IS on the toy env and on robots/crawler.urdf, CMA-ES via crawler::peers);
#  3. the installed program from another folder finds its robots and presets (share/crawler);
#  4. unless CORE=0: the core alone (-DCRAWLER_BUILD_SIM=OFF ...: Eigen only) configured, built,
#     installed and used by the same consumer (toy run only).
#  And, when PYTHON is given, the installed Python module imports and steps the installed robot.
# Usage: run.sh SOURCE_DIR BUILD_DIR WORK_DIR [PYTHON]
set -euo pipefail
src=$1 build=$2 work=$3 python=${4:-}
rm -rf "$work" && mkdir -p "$work"
prefix=$work/prefix
step() { echo "install_test: $*"; }

step "install $build -> $prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
for f in include/crawler/learn/learner.hpp include/crawler/env/crawler_env.hpp \
         include/crawler/io/policy_file.hpp lib/libcrawler_learn.a bin/crawler \
         share/crawler/robots/crawler.urdf share/crawler/assets/experiments/quick.json \
         lib/cmake/crawler/crawlerConfig.cmake lib/cmake/crawler/crawlerConfigVersion.cmake; do
  [ -e "$prefix/$f" ] || { echo "install_test: $prefix/$f was not installed" >&2; exit 1; }
done

consumer() {  # consumer PREFIX DIR: configure, build and run the consumer against PREFIX
  cmake -S "$src/tests/install/consumer" -B "$2" -DCMAKE_PREFIX_PATH="$1" -DCMAKE_BUILD_TYPE=Release > "$2.log"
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

if [ -n "$python" ]; then
  step "installed Python module"
  (cd "$work/elsewhere" && PYTHONPATH="$prefix/lib/python3/dist-packages" "$python" -c "
import crawler, os
assert os.path.dirname(crawler.__file__).startswith('$prefix'), crawler.__file__
e = crawler.CrawlerEnv('$prefix/share/crawler/robots/crawler.urdf')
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
  for f in lib/libcrawler_sim.a lib/libcrawler_env.a include/crawler/env/crawler_env.hpp bin/crawler; do
    if [ -e "$work/core-prefix/$f" ]; then echo "install_test: the core build installed $f" >&2; exit 1; fi
  done
  [ -e "$work/core-prefix/include/crawler/env/env.hpp" ] || { echo "install_test: the core build lacks env/env.hpp" >&2; exit 1; }
  step "consumer against the core package"
  consumer "$work/core-prefix" "$work/core-consumer"
fi
step "ok"
