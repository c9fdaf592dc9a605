#!/usr/bin/python3
"""PPO in PyTorch on crawler.VectorEnv, the Figure-5 protocol (see peers_common.py).

Standard settings (CleanRL's continuous-action PPO, Gymnasium conventions):
  MLP actor and critic, 2 x 64 tanh each, orthogonal init (actor output gain 0.01),
  state-independent log-std (initial 0), actions in [-1, 1] mapped affinely onto the env's box
  (the env clips what falls outside: clip_actions=True), 2 envs (VectorEnv, same_step autoreset),
  512 steps per env per update (1,024 transitions), 10 epochs of minibatches of 64, Adam lr 3e-4
  (eps 1e-5, no annealing), gamma 0.99, GAE lambda 0.95, clip 0.2, value coefficient 0.5,
  entropy coefficient 0, gradient norm clip 0.5, advantages normalised per minibatch;
  truncation at 20 steps bootstraps from the value of the final observation.
Charged: every env step of the vector env (2 per call). Evaluation every 1,000 charged steps:
10 episodes with actions sampled from the current policy (eval_mean, as Figure 5's learners) on a
separate CrawlerEnv and numpy stream, plus one episode with the mean action (eval_mean_action; the
dynamics are deterministic, so one episode is its value).

  PYTHONPATH=build/python /usr/bin/python3 bench/peers/ppo_torch.py --trial 0 --out DIR
"""
import argparse
import os
import sys

import numpy as np
import torch
import torch.nn as nn

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peers_common as pc  # noqa: E402

import crawler  # noqa: E402

NUM_ENVS = 2
NUM_STEPS = 512
EPOCHS = 10
MINIBATCH = 64
LR = 3e-4
GAMMA = 0.99
LAMBDA = 0.95
CLIP = 0.2
VF_COEF = 0.5
ENT_COEF = 0.0
MAX_GRAD_NORM = 0.5


def layer(i, o, gain=np.sqrt(2)):
    lin = nn.Linear(i, o)
    nn.init.orthogonal_(lin.weight, gain)
    nn.init.constant_(lin.bias, 0.0)
    return lin


class Agent(nn.Module):
    def __init__(self, s, j):
        super().__init__()
        self.critic = nn.Sequential(layer(s, 64), nn.Tanh(), layer(64, 64), nn.Tanh(),
                                    layer(64, 1, 1.0))
        self.actor = nn.Sequential(layer(s, 64), nn.Tanh(), layer(64, 64), nn.Tanh(),
                                   layer(64, j, 0.01))
        self.log_std = nn.Parameter(torch.zeros(j))

    def value(self, x):
        return self.critic(x).squeeze(-1)

    def dist(self, x):
        mean = self.actor(x)
        return torch.distributions.Normal(mean, self.log_std.exp().expand_as(mean))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--trial", type=int, required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    trial = args.trial
    torch.set_num_threads(1)
    torch.manual_seed(trial)
    rng_eval = np.random.default_rng(pc.eval_seed(trial, 0))

    envs = crawler.VectorEnv(NUM_ENVS, pc.URDF, max_episode_steps=pc.EPISODE_STEPS, threads=1,
                             autoreset_mode="same_step")
    eval_env = pc.make_env()
    s = envs.single_observation_space.shape[0]
    j = envs.single_action_space.shape[0]
    low = envs.single_action_space.low
    high = envs.single_action_space.high

    def to_env(u):  # [-1, 1] -> the box (clipped by the env)
        return low + (np.asarray(u, dtype=np.float64) + 1.0) * 0.5 * (high - low)

    agent = Agent(s, j)
    opt = torch.optim.Adam(agent.parameters(), lr=LR, eps=1e-5)
    log = pc.TrialLog(args.out, "ppo-torch", trial)

    def record(charged):
        with torch.no_grad():
            def sampled(obs, t):
                d = agent.dist(torch.as_tensor(obs, dtype=torch.float32))
                mean, std = d.mean.numpy(), d.stddev.numpy()
                return to_env(mean + std * rng_eval.standard_normal(j))

            def mean_action(obs, t):
                return to_env(agent.actor(torch.as_tensor(obs, dtype=torch.float32)).numpy())

            m, sd = pc.evaluate(eval_env, sampled)
            ma, _ = pc.episode_value(eval_env, mean_action)
        log.record(charged, m, sd, ma)

    obs_b = torch.zeros((NUM_STEPS, NUM_ENVS, s))
    act_b = torch.zeros((NUM_STEPS, NUM_ENVS, j))
    logp_b = torch.zeros((NUM_STEPS, NUM_ENVS))
    rew_b = torch.zeros((NUM_STEPS, NUM_ENVS))
    done_b = torch.zeros((NUM_STEPS, NUM_ENVS))
    val_b = torch.zeros((NUM_STEPS, NUM_ENVS))

    obs, _ = envs.reset(seed=trial * 1000)
    obs = torch.as_tensor(obs, dtype=torch.float32)
    charged, updates, faults = 0, 0, 0
    record(0)
    while charged < pc.BUDGET:
        n = 0
        for step in range(NUM_STEPS):
            with torch.no_grad():
                d = agent.dist(obs)
                u = d.sample()
                v = agent.value(obs)
            nobs, rew, term, trunc, infos = envs.step(to_env(u.numpy()))
            charged += NUM_ENVS
            rew = torch.as_tensor(rew, dtype=torch.float32)
            faults += int(np.sum(term))
            if np.any(trunc & ~term):  # time limit: bootstrap from the final observation
                final = infos["final_observation"]
                for i in np.nonzero(trunc & ~term)[0]:
                    with torch.no_grad():
                        fo = torch.as_tensor(np.asarray(final[i]), dtype=torch.float32)
                        rew[i] += GAMMA * agent.value(fo)
            obs_b[step], act_b[step], logp_b[step] = obs, u, d.log_prob(u).sum(-1)
            rew_b[step], val_b[step] = rew, v
            done_b[step] = torch.as_tensor(term | trunc, dtype=torch.float32)
            obs = torch.as_tensor(nobs, dtype=torch.float32)
            n = step + 1
            if charged % pc.EVAL_EVERY == 0:
                record(charged)
            if charged >= pc.BUDGET:
                break
        if charged >= pc.BUDGET:
            break  # the budget ends inside this rollout: no more learning to show
        with torch.no_grad():  # GAE(lambda)
            next_v = agent.value(obs)
            adv = torch.zeros((n, NUM_ENVS))
            last = torch.zeros(NUM_ENVS)
            for t in reversed(range(n)):
                nv = next_v if t == n - 1 else val_b[t + 1]
                nonterm = 1.0 - done_b[t]
                delta = rew_b[t] + GAMMA * nv * nonterm - val_b[t]
                last = delta + GAMMA * LAMBDA * nonterm * last
                adv[t] = last
            ret = adv + val_b[:n]
        b_obs, b_act = obs_b[:n].reshape(-1, s), act_b[:n].reshape(-1, j)
        b_logp, b_adv, b_ret = logp_b[:n].reshape(-1), adv.reshape(-1), ret.reshape(-1)
        size = b_obs.shape[0]
        for _ in range(EPOCHS):
            perm = torch.randperm(size)
            for k in range(0, size, MINIBATCH):
                idx = perm[k:k + MINIBATCH]
                d = agent.dist(b_obs[idx])
                logp = d.log_prob(b_act[idx]).sum(-1)
                ratio = (logp - b_logp[idx]).exp()
                a = b_adv[idx]
                a = (a - a.mean()) / (a.std() + 1e-8)
                pg = torch.max(-a * ratio, -a * ratio.clamp(1 - CLIP, 1 + CLIP)).mean()
                vloss = 0.5 * ((agent.value(b_obs[idx]) - b_ret[idx]) ** 2).mean()
                loss = pg + VF_COEF * vloss - ENT_COEF * d.entropy().sum(-1).mean()
                opt.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(agent.parameters(), MAX_GRAD_NORM)
                opt.step()
        updates += 1
    log.write(updates=updates, faulted_steps=faults, final_log_std=agent.log_std.tolist(),
              num_envs=NUM_ENVS, steps_per_update=NUM_ENVS * NUM_STEPS)


if __name__ == "__main__":
    main()
