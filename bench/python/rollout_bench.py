#!/usr/bin/env python3
"""A Python rollout of N steps (1,000) against the same rollout in C++.

Both run the same random actions on the same CrawlerEnv from reset(seed=0): Python calls
env.step(action) once per step (numpy in, the Gymnasium 5-tuple out); C++ runs the loop of
CrawlerEnv::step inside CrawlerEnv.rollout (one call, the GIL released). The rewards must be
identical; the ratio Python / C++ is the cost of the Python side. One run each, after a short
warm-up of both.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/rollout_bench.py [URDF] [N] [REPEAT]
"""
import sys
import time

import numpy as np

import crawler


def main():
    urdf = sys.argv[1] if len(sys.argv) > 1 else "robots/crawler.urdf"
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 1000
    repeat = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    env = crawler.CrawlerEnv(urdf)
    actions = np.random.default_rng(0).uniform(size=(n, env.action_space.shape[0]))

    env.rollout(actions[:100])  # warm-up
    env.reset(seed=0)
    for a in actions[:100]:
        env.step(a)

    def in_cpp():
        t0 = time.perf_counter()
        rewards = env.rollout(actions, seed=0)
        return time.perf_counter() - t0, rewards

    def in_python():
        t0 = time.perf_counter()
        env.reset(seed=0)
        step = env.step
        rewards = np.empty(n)
        for i, a in enumerate(actions):
            rewards[i] = step(a)[1]
        return time.perf_counter() - t0, rewards

    # One run is one rollout each; with --repeat K the two alternate K times and the fastest of
    # each counts (a shared machine's load then hits both alike).
    times_cpp, times_py = [], []
    for _ in range(repeat):
        t, cpp = in_cpp()
        times_cpp.append(t)
        t, py = in_python()
        times_py.append(t)
    t_cpp, t_py = min(times_cpp), min(times_py)

    same = np.array_equal(cpp, py)
    print(f"{urdf}: {n} steps per rollout, best of {repeat}")
    print(f"C++ rollout     {t_cpp * 1e3:8.1f} ms  ({n / t_cpp:,.0f} steps/s)")
    print(f"Python rollout  {t_py * 1e3:8.1f} ms  ({n / t_py:,.0f} steps/s)")
    print(f"ratio Python / C++: {t_py / t_cpp:.3f} ({100 * (t_py / t_cpp - 1):+.1f} %), "
          f"rewards identical: {same}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
