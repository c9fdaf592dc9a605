#!/usr/bin/python3
"""An optuna study over the paper's policy class, the Figure-5 protocol (see peers_common.py).

A trial is a crawler.Policy of the sigmoid-gaussian class ((2S+1)J = 14 parameters for the
default crawler), each parameter in [-10, 10] (the pagmo peers' box: the sigmoids are saturated
beyond), valued by ONE 20-step episode with sampled actions (charged 20 steps): 1,500 trials in
the 30,000-step budget. Every 1,000 charged steps (50 trials) the study's best trial so far (by
its one-episode value, as the naive GA's and the pagmo peers' best) runs 10 evaluation
episodes on a separate env and stream (not charged); at 0 steps that is the first trial's policy.

Samplers: --sampler tpe: optuna.samplers.TPESampler(seed, multivariate=True) (optuna's
multivariate TPE; independent TPE of Debian's optuna 3.1, whose truncated normal is pure
Python, took 0.35 s a trial at 400 trials here, too slow for 1,500-trial studies on this
machine); --sampler cmaes: optuna.samplers.CmaEsSampler(seed) (python3-cmaes; its defaults: x0
the box centre, sigma0 = box width / 6, population 4 + 3 ln 14).

  PYTHONPATH=build/python /usr/bin/python3 bench/peers/optuna_study.py --sampler tpe --trial 0 --out DIR
"""
import argparse
import os
import sys
import warnings

import numpy as np
import optuna

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peers_common as pc  # noqa: E402

import crawler  # noqa: E402

BOX = 10.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sampler", choices=["tpe", "cmaes"], required=True)
    ap.add_argument("--trial", type=int, required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    trial = args.trial
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)

    env, eval_env = pc.make_env(), pc.make_env()
    s, j = env.observation_space.shape[0], env.action_space.shape[0]
    size = crawler.Policy(s, j).parameters.shape[0]  # (2S+1)J
    names = [f"theta{k}" for k in range(size)]
    space = {n: optuna.distributions.FloatDistribution(-BOX, BOX) for n in names}
    if args.sampler == "tpe":
        sampler = optuna.samplers.TPESampler(seed=trial, multivariate=True)
    else:
        sampler = optuna.samplers.CmaEsSampler(seed=trial)
    study = optuna.create_study(direction="maximize", sampler=sampler)
    method = f"optuna-{args.sampler}"
    log = pc.TrialLog(args.out, method, trial)

    def params_of(t):
        return np.array([t.params[n] for n in names])

    def record(charged, theta):
        p = crawler.Policy(s, j, theta)
        p.seed(pc.eval_seed(trial, charged))
        m, sd = pc.evaluate(eval_env, lambda obs, t: p.sample(obs, t=t))
        log.record(charged, m, sd)

    charged, k = 0, 0
    while charged < pc.BUDGET:
        t = study.ask(space)
        theta = params_of(t)
        if charged == 0:
            record(0, theta)
        p = crawler.Policy(s, j, theta)
        p.seed(trial * 100_000 + k)  # the training stream
        value, steps = pc.episode_value(env, lambda obs, tt: p.sample(obs, t=tt))
        study.tell(t, value)
        charged += steps
        k += 1
        if charged % pc.EVAL_EVERY == 0 or charged >= pc.BUDGET:
            record(charged, params_of(study.best_trial))
    log.write(sampler=type(sampler).__name__, box=[-BOX, BOX], parameters=size,
              study_trials=k, best_own_value=study.best_value, optuna=optuna.__version__)


if __name__ == "__main__":
    main()
