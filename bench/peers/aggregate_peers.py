#!/usr/bin/python3
"""Aggregates the Python peers' trials (OUT/runs/<method>-<trial>.csv) as `crawler experiment`
aggregates Figure 5's: the mean curve over trials at every 1,000 steps, its first point at or
above the threshold, each trial's first record at or above it, the value at 30,000 steps (mean
and sample sd over trials) and its distance from the random policy in standard errors
((mean - random) / (sd / sqrt(n))). Threshold and random level: Figure 5's summary.json.
Writes OUT/curves.csv, OUT/summary.json and OUT/python-peers.png (gnuplot, beside Figure 5's
ga-is, xnes and cmaes mean curves)."""
import argparse
import csv
import glob
import json
import math
import os
import subprocess

import numpy as np

METHODS = ["ppo-torch", "optuna-tpe", "optuna-cmaes"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True)
    ap.add_argument("--figure5", required=True)
    ap.add_argument("--wall", type=float, default=None)
    ap.add_argument("--jobs", type=int, default=None)
    args = ap.parse_args()
    with open(os.path.join(args.figure5, "summary.json")) as f:
        fig5 = json.load(f)
    threshold = fig5["threshold"]
    random_mean = fig5["reference"]["random_policy_mean"]

    rows, metas = {}, {}
    for path in sorted(glob.glob(os.path.join(args.out, "runs", "*.csv"))):
        with open(path) as f:
            for r in csv.DictReader(f):
                rows.setdefault(r["method"], {}).setdefault(int(r["trial"]), []).append(r)
        with open(path[:-4] + ".json") as f:
            m = json.load(f)
        metas.setdefault(m["method"], {})[m["trial"]] = m

    summary = {"unit": "cm/step", "threshold": threshold, "random_policy_mean": random_mean,
               "protocol": "30,000 charged env steps per trial; every 1,000 charged steps 10 "
                           "evaluation episodes of 20 steps, sampled actions, separate env and "
                           "stream; value = mean reward per step",
               "command": "bench/peers/run_python_peers.sh", "wall_seconds": args.wall,
               "jobs": args.jobs, "methods": {}}
    with open(os.path.join(args.out, "curves.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["method", "trial", "env_steps", "eval_mean", "eval_std", "eval_mean_action"])
        for m in METHODS:
            for t in sorted(rows.get(m, {})):
                for r in rows[m][t]:
                    w.writerow([m, t, r["env_steps"], r["eval_mean"], r["eval_std"],
                                r["eval_mean_action"]])
    dat = []
    for m in METHODS:
        trials = rows.get(m, {})
        if not trials:
            continue
        ids = sorted(trials)
        steps = sorted({int(r["env_steps"]) for r in trials[ids[0]]})
        curve = []
        for c in steps:
            v = [float(next(r["eval_mean"] for r in trials[t] if int(r["env_steps"]) == c))
                 for t in ids]
            curve.append((c, float(np.mean(v)), float(np.std(v, ddof=1)) if len(v) > 1 else 0.0))
        first = next((c for c, mu, _ in curve if mu >= threshold), None)
        per_trial = []
        for t in ids:
            per_trial.append(next((int(r["env_steps"]) for r in trials[t]
                                   if float(r["eval_mean"]) >= threshold), None))
        final = [float(trials[t][-1]["eval_mean"]) for t in ids]
        n = len(final)
        mean, sd = float(np.mean(final)), float(np.std(final, ddof=1)) if n > 1 else 0.0
        s = {"trials": n, "trial_ids": ids, "steps_to_threshold": first,
             "trial_steps_to_threshold": per_trial,
             "trials_reaching": sum(x is not None for x in per_trial),
             "final_eval_mean": mean, "final_eval_std": sd, "final_values": final,
             "above_random_standard_errors": (mean - random_mean) / (sd / math.sqrt(n))
             if sd > 0 else None,
             "mean_curve_peak": max(mu for _, mu, _ in curve),
             "mean_curve": {str(c): mu for c, mu, _ in curve},
             "trial_wall_seconds": [metas[m][t]["wall_seconds"] for t in ids]}
        if m == "ppo-torch":
            fa = [float(trials[t][-1]["eval_mean_action"]) for t in ids]
            s["final_mean_action_mean"] = float(np.mean(fa))
            s["final_mean_action_std"] = float(np.std(fa, ddof=1)) if n > 1 else 0.0
        summary["methods"][m] = s
        dat.append((m, curve))
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)

    # the plot: these mean curves beside Figure 5's ga-is, xnes and cmaes
    fig5_curves = {}
    with open(os.path.join(args.figure5, "curves.csv")) as f:
        for r in csv.DictReader(f):
            fig5_curves.setdefault(r["method"], []).append((int(r["env_steps"]), float(r["mean"])))
    datpath = os.path.join(args.out, "python-peers.dat")
    blocks = []
    with open(datpath, "w") as f:
        for m, curve in dat:
            n = summary["methods"][m]["trials"]
            blocks.append(f"{m} ({n} trials, bench/peers)")
            f.write(f"# {m}\n" + "".join(f"{c} {mu} {sd}\n" for c, mu, sd in curve) + "\n\n")
        for m in ["ga-is", "xnes", "cmaes"]:
            if m in fig5_curves:
                blocks.append(f"{m} (Figure 5, 10 trials)")
                f.write(f"# {m}\n" + "".join(f"{c} {mu}\n" for c, mu in fig5_curves[m]) + "\n\n")
    plots = [f"'{datpath}' index {i} using 1:2 with lines lw {3 if i < len(dat) else 1.5} "
             f"{'' if i < len(dat) else 'dt 2 '}title '{b}'" for i, b in enumerate(blocks)]
    plots.append(f"{threshold} with lines lc 'dark-gray' lw 1.5 dt 2 title 'threshold {threshold:.2f}'")
    plots.append(f"{random_mean} with lines lc 'black' dt 3 title 'random policy'")
    script = (f"set terminal pngcairo size 900,560\nset output '{os.path.join(args.out, 'python-peers.png')}'\n"
              "set xlabel 'charged env steps'\nset ylabel 'evaluation: mean reward per step (cm/step)'\n"
              "set key bottom right\nset grid\nset xrange [0:30000]\n"
              "set title 'Python peers (mean curves) beside Figure 5'\nplot " + ", ".join(plots) + "\n")
    try:
        subprocess.run(["gnuplot"], input=script.encode(), check=True)
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"no plot: {e}")
    for m, s in summary["methods"].items():
        print(f"{m}: {s['trials']} trials, steps to {threshold:.2f}: {s['steps_to_threshold']}, "
              f"reaching {s['trials_reaching']}/{s['trials']}, at 30,000 "
              f"{s['final_eval_mean']:.2f} ± {s['final_eval_std']:.2f}, "
              f"{s['above_random_standard_errors']} SE above random")


if __name__ == "__main__":
    main()
