#!/usr/bin/env python3
"""Physics rate against fidelity and training time, on one robot (the default crawler).

1. Random actions (50 episodes x 20 uniformly random steps, numpy seed 0) at 120, 180, 240,
   480 and 1000 Hz: mean reward per step, the sd of the episodes' means, wall time, substeps.
2. GA-IS, 30,000 steps, seeds 0-3, trained at 120 and at 240 Hz on THREADS threads (2): the
   wall time of the four trainings, and each final policy's value (30 sampled 20-step episodes) at
   its own rate and at the other one: does a policy learned on the coarse physics carry over?

    PYTHONPATH=build/python /usr/bin/python3 bench/python/physics_rate.py [URDF] [THREADS]
"""
import os
import sys
import time

import numpy as np

import crawler


def value(policy, env, episodes=30, steps=20, seed0=1000):
    values = []
    for e in range(episodes):
        obs, _ = env.reset(seed=e)
        total = 0.0
        for t in range(steps):
            obs, reward, terminated, _, _ = env.step(policy.sample(obs, seed0 + 1000 * e + t))
            total += reward
            if terminated:
                break
        values.append(total / steps)
    return float(np.mean(values))


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    urdf = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "../../robots/crawler.urdf")
    threads = int(sys.argv[2]) if len(sys.argv) > 2 else 2
    print("random actions, 50 episodes x 20 steps:")
    for hz in (120, 180, 240, 480, 1000):
        env = crawler.CrawlerEnv(urdf, physics_hz=float(hz))
        rng = np.random.default_rng(0)
        means, substeps, t0 = [], 0, time.perf_counter()
        for e in range(50):
            env.reset(seed=e)
            total = 0.0
            for _ in range(20):
                _, reward, _, _, info = env.step(rng.uniform(0, 1, size=env.action_space.shape))
                total += reward
                substeps += info["substeps"]
            means.append(total / 20)
        m = np.array(means)
        print(f"  {hz:5d} Hz: mean {m.mean():+.3f} cm/step, sd of episode means {m.std(ddof=1):.3f}, wall {time.perf_counter() - t0:.2f} s, "
              f"{substeps} substeps")
    envs = {hz: crawler.CrawlerEnv(urdf, physics_hz=float(hz)) for hz in (120, 240)}
    print(f"GA-IS, 30,000 steps, seeds 0-3, {threads} threads:")
    for hz, other in ((120, 240), (240, 120)):
        wall, own, moved = 0.0, [], []
        for seed in range(4):
            t0 = time.perf_counter()
            r = crawler.train("ga-is", steps=30000, seed=seed, urdf=urdf,
                              env_config={"physics_hz": float(hz)}, threads=threads)
            wall += time.perf_counter() - t0
            own.append(value(r.policy, envs[hz]))
            moved.append(value(r.policy, envs[other]))
        print(f"  trained at {hz} Hz: {wall:.1f} s of training for 4 runs ({wall / 4:.1f} s "
              f"each); value at {hz} Hz {np.mean(own):.2f} "
              f"({' '.join(f'{v:.2f}' for v in own)}), the same policies at {other} Hz "
              f"{np.mean(moved):.2f} ({' '.join(f'{v:.2f}' for v in moved)})")


if __name__ == "__main__":
    main()
