#!/usr/bin/env python3
"""crawler.VectorEnv(n) against n CrawlerEnvs stepped in a Python loop: env steps per second.

Both step the same random actions (independent per env, uniform in the box) through episodes of
the default M = 20 with autoreset: the vector env in one call per step (its n steps in C++ on
`threads` threads, the GIL released; next-step autoreset), the single envs one env.step() each,
reset by Python when an episode ends (the same episodes: the rewards must be identical). Rounds
alternate so that a shared machine's load hits both alike; the best round of each counts. Also
shown: the vector env on 1 thread (its own overhead, no parallelism), one single env, and what
the machine gives two threads at the time: n CrawlerEnv.rollout() calls (C++ loops, the GIL
released) in n Python threads against one after the other (on a machine shared with other work
this ceiling bounds the ratio), and the lockstep bound: a vector step lasts as long as its
longest env step, and the crawler's steps last 3 to 240 substeps, so even n free cores give at
most (all substeps) / (the longest step's substeps, summed over the calls). Past that bound: the vector env's
asynchronous API (send/recv, batch_size 1: each result is answered with that env's next action
as soon as it comes, so neither thread waits for the other's env), checked to give every env the
same rewards as the lockstep run; and collect(policy, steps), where each env's policy calls run
on that env's own worker thread (no hand-off between threads at all), checked the same way.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/vector_env_bench.py [N] [STEPS] [ROUNDS] [URDF]
"""
import os
import sys
import threading
import time

import numpy as np

import crawler


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 2
    steps = int(sys.argv[2]) if len(sys.argv) > 2 else 2000
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 3
    urdf = sys.argv[4] if len(sys.argv) > 4 else "robots/crawler.urdf"
    vec = crawler.VectorEnv(n, urdf, threads=n)
    vec1 = crawler.VectorEnv(n, urdf, threads=1)
    singles = [crawler.CrawlerEnv(urdf) for _ in range(n)]
    J = vec.single_action_space.shape[0]
    actions = np.random.default_rng(0).uniform(size=(steps, n, J))

    substeps = np.zeros((steps, n))

    def run_vector(v):
        v.reset(seed=0)
        rewards = np.empty((steps, n))
        t0 = time.perf_counter()
        for k in range(steps):
            _, rewards[k], _, _, infos = v.step(actions[k])
            if "substeps" in infos:
                substeps[k] = infos["substeps"]
        return time.perf_counter() - t0, rewards

    def run_singles(envs):
        for i, e in enumerate(envs):
            e.reset(seed=i)
        pending = [False] * len(envs)
        rewards = np.zeros((steps, len(envs)))
        t0 = time.perf_counter()
        for k in range(steps):
            for i, e in enumerate(envs):
                if pending[i]:  # Gymnasium's next-step autoreset, as the vector env does
                    e.reset()
                    pending[i] = False
                    continue
                _, rewards[k, i], terminated, truncated, _ = e.step(actions[k, i])
                pending[i] = terminated or truncated
        return time.perf_counter() - t0, rewards

    vec_async = crawler.VectorEnv(n, urdf, threads=n, batch_size=1)
    # EnvPool's usual setting: twice as many envs as threads, a batch of `threads`
    vec_pool = crawler.VectorEnv(2 * n, urdf, threads=n, batch_size=n)
    actions2 = np.random.default_rng(1).uniform(size=(steps, 2 * n, J))

    def run_async(v, acts):
        # every result is answered at once with that env's next action (acts[k % steps, i]
        # for its k-th step), until steps * num_envs steps came back; then the last ones in
        # flight are drained. Env i's first `steps` rewards are kept, to check against step().
        m = v.num_envs
        v.async_reset(seed=0)
        done = [-1] * m  # per env: steps received (-1: its reset row still to come)
        rewards = np.empty((steps, m))
        got = 0
        t0 = time.perf_counter()
        while got < steps * m:
            _, r, _, _, infos = v.recv()
            ids = infos["env_id"].tolist()
            for i, ri in zip(ids, r):
                if 0 <= done[i] < steps:
                    rewards[done[i], i] = ri
                got += done[i] >= 0
                done[i] += 1
            v.send(acts[[done[i] % steps for i in ids], ids], ids)
        t = time.perf_counter() - t0
        for _ in range(m // v.batch_size):  # every env has one step in flight
            v.recv()
        return t * steps * m / got, rewards

    def run_collect(v):
        # collect(): the policy (here env i's next row of the same actions) is asked on env
        # i's worker thread, so no step waits for a hand-off between threads
        v.reset(seed=0)
        calls = [0] * n

        def policy(obs, i):
            k = calls[i]
            calls[i] = k + 1
            return actions[k, i]
        t0 = time.perf_counter()
        _, _, rewards, _, _, _ = v.collect(policy, steps)
        return time.perf_counter() - t0, rewards

    flat = actions.reshape(steps * n, J)[:steps]

    def run_rollouts(parallel):
        t0 = time.perf_counter()
        if parallel:
            threads = [threading.Thread(target=e.rollout, args=(flat,)) for e in singles]
            for t in threads:
                t.start()
            for t in threads:
                t.join()
        else:
            for e in singles:
                e.rollout(flat)
        return time.perf_counter() - t0

    run_vector(vec), run_singles(singles), run_async(vec_async, actions)  # warm-up
    run_collect(vec)
    best = {"vector": np.inf, "vector1": np.inf, "singles": np.inf, "single": np.inf,
            "rollouts": np.inf, "rollouts_parallel": np.inf, "async": np.inf, "pool": np.inf,
            "collect": np.inf}
    for _ in range(rounds):
        t, rc = run_collect(vec)
        best["collect"] = min(best["collect"], t)
        t, rv = run_vector(vec)
        best["vector"] = min(best["vector"], t)
        t, ra = run_async(vec_async, actions)
        best["async"] = min(best["async"], t)
        t, _ = run_async(vec_pool, actions2)
        best["pool"] = min(best["pool"], t)
        t, rs = run_singles(singles)
        best["singles"] = min(best["singles"], t)
        t, r1 = run_vector(vec1)
        best["vector1"] = min(best["vector1"], t)
        t, _ = run_singles(singles[:1])
        best["single"] = min(best["single"], t)
        best["rollouts"] = min(best["rollouts"], run_rollouts(False))
        best["rollouts_parallel"] = min(best["rollouts_parallel"], run_rollouts(True))
    same = (np.array_equal(rv, rs) and np.array_equal(rv, r1) and np.array_equal(rv, ra)
            and np.array_equal(rv, rc))
    total = steps * n
    print(f"{urdf}: {steps} calls x {n} envs, M = 20 with autoreset, best of {rounds} rounds, "
          f"{os.cpu_count()} cores")
    print(f"VectorEnv({n}, threads={n})      {total / best['vector']:8,.0f} env steps/s")
    print(f"VectorEnv({n}, threads=1)      {total / best['vector1']:8,.0f} env steps/s")
    print(f"{n} CrawlerEnvs, Python loop    {total / best['singles']:8,.0f} env steps/s")
    print(f"1 CrawlerEnv, Python loop      {steps / best['single']:8,.0f} env steps/s")
    # lockstep: a call lasts as long as its longest step, so with steps of unequal length even
    # free cores cannot give more than (all substeps) / (the longest step's substeps per call)
    bound = substeps.sum() / substeps.max(axis=1).sum()
    print(f"lockstep bound of these episodes (substeps / longest step's per call): {bound:.2f}")
    print(f"machine's ceiling now: {n} C++ rollouts in {n} threads / one after the other: "
          f"{best['rollouts'] / best['rollouts_parallel']:.2f}")
    print(f"VectorEnv({n}, threads={n}, batch_size=1), send/recv {total / best['async']:8,.0f} env steps/s")
    print(f"VectorEnv({2 * n}, threads={n}, batch_size={n}), send/recv {2 * total / best['pool']:8,.0f} env steps/s")
    print(f"ratio VectorEnv({n}, threads={n}) / {n} CrawlerEnvs: "
          f"{best['singles'] / best['vector']:.2f} (lockstep step())")
    print(f"ratio VectorEnv({n}, threads={n}, batch_size=1) send/recv / 1 CrawlerEnv: "
          f"{(total / best['async']) / (steps / best['single']):.2f}, / {n} CrawlerEnvs: "
          f"{best['singles'] / best['async']:.2f}; rewards identical: {same}")
    print(f"ratio VectorEnv({2 * n}, threads={n}, batch_size={n}) send/recv / 1 CrawlerEnv: "
          f"{(2 * total / best['pool']) / (steps / best['single']):.2f}")
    print(f"VectorEnv({n}, threads={n}).collect(policy) {total / best['collect']:8,.0f} env steps/s")
    print(f"ratio VectorEnv({n}, threads={n}).collect / 1 CrawlerEnv: "
          f"{(total / best['collect']) / (steps / best['single']):.2f}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
