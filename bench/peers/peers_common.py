"""Shared by the Python peers (ppo_torch.py, optuna_study.py): the Figure-5 protocol through the
public Python API of `crawler` only.

Protocol (README, "Figure 5: learning curves"): BUDGET = 30,000 charged env steps per trial;
every EVAL_EVERY = 1,000 charged steps (and at 0) the method's current policy runs EVAL_EPISODES
= 10 evaluation episodes of EPISODE_STEPS = 20 steps with sampled actions on an env and a random
stream of their own (not charged); an episode's value is its mean reward per step (cm/step).
"""
import csv
import json
import os
import time

import numpy as np

import crawler

BUDGET = 30_000
EVAL_EVERY = 1_000
EVAL_EPISODES = 10
EPISODE_STEPS = 20  # the paper's M
URDF = "robots/crawler.urdf"  # the default robot (crawler.data_path finds it)


def make_env():
    return crawler.CrawlerEnv(URDF, max_episode_steps=EPISODE_STEPS)


def episode_value(env, act, reset_seed=0):
    """One episode of `env` with act(obs, t) -> action; its mean reward per step and steps."""
    obs, _ = env.reset(seed=reset_seed)
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, _ = env.step(act(obs, steps))
        total += float(reward)
        steps += 1
        if terminated or truncated:
            return total / steps, steps


def evaluate(env, act, episodes=EVAL_EPISODES):
    values = [episode_value(env, act, reset_seed=k)[0] for k in range(episodes)]
    return float(np.mean(values)), float(np.std(values, ddof=1)) if episodes > 1 else 0.0


def eval_seed(trial, env_steps):
    """The evaluation stream of a record: apart from every training stream."""
    return 1_000_003 * (trial + 1) + env_steps + 7


class TrialLog:
    """Per-trial records, written to OUT/runs/<method>-<trial>.csv when the trial ends."""

    def __init__(self, out, method, trial):
        self.path = os.path.join(out, "runs", f"{method}-{trial}.csv")
        self.method, self.trial, self.rows = method, trial, []
        self.start = time.time()

    def record(self, env_steps, mean, std, mean_action=None):
        self.rows.append((env_steps, mean, std, mean_action))
        extra = "" if mean_action is None else f" (mean action {mean_action:.3f})"
        print(f"{self.method} trial {self.trial}: {env_steps:6d} steps eval {mean:.3f} ± {std:.3f}"
              f"{extra}  [{time.time() - self.start:.0f} s]", flush=True)

    def write(self, **info):
        os.makedirs(os.path.dirname(self.path), exist_ok=True)
        tmp = self.path + ".tmp"
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["method", "trial", "env_steps", "eval_mean", "eval_std", "eval_mean_action"])
            for s, m, sd, ma in self.rows:
                w.writerow([self.method, self.trial, s, repr(m), repr(sd),
                            "" if ma is None else repr(ma)])
        os.replace(tmp, self.path)
        meta = dict(method=self.method, trial=self.trial, wall_seconds=time.time() - self.start,
                    **info)
        with open(self.path[:-4] + ".json", "w") as f:
            json.dump(meta, f, indent=1)
