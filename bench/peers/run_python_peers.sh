#!/bin/bash
# The Python peers of Figure 5 (issue 25 item 3): PPO in PyTorch and optuna studies (TPE, CMA)
# through the public Python API of the `crawler` module, the Figure-5 protocol, then
# assets/results/python-peers/{curves.csv,summary.json,python-peers.png}.
#   bench/peers/run_python_peers.sh [TRIALS=10] [JOBS=2] [TIME_LIMIT_SECONDS=0: none]
# Needs: apt-get install -y --no-install-recommends python3-torch python3-optuna python3-cmaes
# Trials run as separate processes, JOBS at a time, interleaved by seed (ppo 0, cmaes 0, tpe 0,
# ppo 1, ...); a trial whose runs/<method>-<trial>.csv exists is kept (a rerun completes the set);
# with a time limit, no trial starts after it (those trials are missing from the summary, which
# says how many each method has). PYTHONPATH defaults to build/python of this checkout.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
trials=${1:-10}; jobs=${2:-2}; limit=${3:-0}
out=${OUT:-$root/assets/results/python-peers}
export PYTHONPATH=${PYTHONPATH:-$root/build/python}
export OMP_NUM_THREADS=1
mkdir -p "$out/runs"
start=$(date +%s)
export root out start limit
job() {  # method trial
  local f="$out/runs/$1-$2.csv"
  [ -e "$f" ] && { echo "kept $f"; return 0; }
  if [ "$limit" -gt 0 ] && [ $(( $(date +%s) - start )) -ge "$limit" ]; then
    echo "time limit: $1 trial $2 not started"; return 0
  fi
  case $1 in
    ppo-torch) /usr/bin/python3 "$root/bench/peers/ppo_torch.py" --trial "$2" --out "$out" ;;
    optuna-tpe) /usr/bin/python3 "$root/bench/peers/optuna_study.py" --sampler tpe --trial "$2" --out "$out" ;;
    optuna-cmaes) /usr/bin/python3 "$root/bench/peers/optuna_study.py" --sampler cmaes --trial "$2" --out "$out" ;;
  esac > "$out/runs/$1-$2.log" 2>&1 && tail -n 1 "$out/runs/$1-$2.log"
}
export -f job
for t in $(seq 0 $((trials - 1))); do
  for m in ppo-torch optuna-cmaes optuna-tpe; do echo "$m $t"; done
done | xargs -P "$jobs" -L 1 bash -c 'job "$@"' _
wall=$(( $(date +%s) - start ))
/usr/bin/python3 "$root/bench/peers/aggregate_peers.py" --out "$out" --figure5 "$root/assets/results/figure5" --wall "$wall" --jobs "$jobs"
