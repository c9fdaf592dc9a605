#!/usr/bin/env bash
# `mpirun -np 2 crawler experiment` against the same experiment in one process: summary.json,
# curves.csv, figure6.csv, config.json and every trial's curve.csv, checkpoint.bin and policy.json
# must be byte-identical; a refused experiment must fail every rank with the one-line error and
# a non-zero exit.
# Usage: run.sh CRAWLER_EXE WORK_DIR
set -euo pipefail
exe=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
# this machine runs CI as root; 2 ranks on a 2-core machine (or fewer) need --oversubscribe
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
base=(experiment --preset quick --trials 2 --steps 1800 --jobs 1)
args=("${base[@]}" --quiet)

mpirun -np 2 "$exe" "${args[@]}" --out "$work/mpi" > "$work/mpi.out"
"$exe" "${args[@]}" --out "$work/one" > "$work/one.out"
grep -q "8 runs on 1 job x 2 ranks" "$work/mpi.out" || { echo "FAIL: not run on 2 ranks:"; cat "$work/mpi.out"; exit 1; }
grep -q '"ranks": 2' "$work/mpi/timing.json" || { echo "FAIL: timing.json does not say 2 ranks"; exit 1; }
for f in summary.json curves.csv figure6.csv config.json; do
  cmp "$work/mpi/$f" "$work/one/$f" || { echo "FAIL: $f differs"; exit 1; }
done
n=0
for c in "$work"/one/*/trial_*/curve.csv "$work"/one/*/trial_*/checkpoint.bin "$work"/one/*/trial_*/policy.json; do
  rel=${c#"$work/one/"}
  cmp "$c" "$work/mpi/$rel" || { echo "FAIL: $rel differs"; exit 1; }
  n=$((n + 1))
done
[ "$n" -eq 24 ] || { echo "FAIL: $n trial files, expected 8 trials x 3"; exit 1; }

# --resume on 2 ranks: rank 0 finds the runs that are missing or incomplete (one folder gone,
# one without its checkpoint.bin) and the ranks run only those; the outputs are the same bytes again
rm -rf "$work/mpi/ga-is/trial_1" "$work/mpi/naive-ga-1/trial_0/checkpoint.bin" "$work/mpi/summary.json" "$work/mpi/curves.csv"
mpirun -np 2 "$exe" "${base[@]}" --out "$work/mpi" --resume > "$work/resume.out" 2> "$work/resume.err"
grep -q "resume: 7 of 9 runs already in" "$work/resume.err" || { echo "FAIL: resume did not reuse 7 runs:"; cat "$work/resume.err"; exit 1; }
grep -q "naive-ga-1/trial_0/checkpoint.bin: missing (the run had not reached its first record): running it again" "$work/resume.err" ||
  { echo "FAIL: the incomplete run was not named:"; cat "$work/resume.err"; exit 1; }
for f in summary.json curves.csv figure6.csv config.json ga-is/trial_1/curve.csv naive-ga-1/trial_0/curve.csv \
         ga-is/trial_1/checkpoint.bin naive-ga-1/trial_0/policy.json; do
  cmp "$work/mpi/$f" "$work/one/$f" || { echo "FAIL: $f differs after --resume"; exit 1; }
done

# a budget no method can start with: every rank refuses it, the job fails, nothing is left
set +e
mpirun -np 2 "$exe" experiment --preset quick --steps 500 --out "$work/refused" --quiet \
  > "$work/refused.out" 2> "$work/refused.err"
code=$?
set -e
[ "$code" -ne 0 ] || { echo "FAIL: a refused experiment exited 0"; exit 1; }
grep -q "^crawler: error: .*does not fit in the budget of 500 steps" "$work/refused.err" ||
  { echo "FAIL: no one-line error:"; cat "$work/refused.err"; exit 1; }
[ ! -e "$work/refused" ] || { echo "FAIL: a refused experiment left $work/refused"; exit 1; }
echo "mpi: 2 ranks = 1 process, byte for byte ($n runs), also after --resume; a refused experiment fails every rank"
