"""crawler: teach a simulated URDF robot to walk with a GA and importance sampling.

    import crawler
    env = crawler.CrawlerEnv("robots/crawler.urdf")
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.high)

The environment follows Gymnasium's API (reset/step, observation_space/action_space); when
gymnasium is installed, CrawlerEnv is a gymnasium.Env and its spaces are gymnasium Boxes.
train() runs any learning method (METHODS) for a budget; Policy / load_policy() read and write
policy.json in the format of `crawler train`; Renderer gives frames as H x W x 3 uint8 arrays.
Bad input raises ValueError (TypeError for an unknown keyword option) with a one-line message;
an integer keyword refuses a float or bool as `crawler train`'s flags refuse "1e3". A train in
which most episodes fault raises PhysicsFault (a RuntimeError).
"""

import os
import numpy as _np

from ._crawler import (PhysicsFault, Policy, TrainResult, load_policy, read_png, write_gif,
                       write_png)
from . import _crawler

try:  # optional: the API has Gymnasium's shape either way
    import gymnasium as _gym
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None

__all__ = ["Box", "CrawlerEnv", "PhysicsFault", "Policy", "Renderer", "TrainResult", "load_policy", "train",
           "read_png", "write_png", "write_gif", "METHODS", "method_settings"]

METHODS = tuple(_crawler._methods())


class Box:
    """A box of float64 vectors: low <= x <= high (Gymnasium's Box without gymnasium)."""

    def __init__(self, low, high):
        self.low = _np.asarray(low, dtype=_np.float64)
        self.high = _np.asarray(high, dtype=_np.float64)
        self.shape = self.low.shape
        self.dtype = _np.dtype(_np.float64)

    def contains(self, x):
        x = _np.asarray(x)
        return x.shape == self.shape and bool(_np.all(x >= self.low) and _np.all(x <= self.high))

    __contains__ = contains

    def sample(self, rng=None):
        rng = rng if rng is not None else _np.random.default_rng()
        return rng.uniform(self.low, self.high)

    def __repr__(self):
        return f"Box({self.low.tolist()}, {self.high.tolist()}, shape={self.shape})"


def _box(low, high):
    if _gym is not None:
        return _gym.spaces.Box(low=low, high=high, dtype=_np.float64)
    return Box(low, high)


_Base = _gym.Env if _gym is not None else object


class CrawlerEnv(_Base):
    """A URDF robot in Bullet (any URDF): observation = joint angles in [0,1] then touch bits,
    action = servo targets in [0,1]. A step runs until the servos reach their targets, a touch
    bit changes or 1 s passes; reward = forward travel [cm/step].

    config: the fields of the C++ CrawlerEnvConfig (physics_hz, step_timeout, reward=
    "displacement"|"speed"|"reach", reach_link, reach_x, ...); package_paths, fixed_base
    (None: from the URDF) and touch_links load the robot as `crawler train`'s --package-path,
    --fixed-base/--floating-base and --touch-link do; max_episode_steps (default None) truncates episodes;
    render_mode "rgb_array" makes render() return a frame (render_width/render_height).
    info of a step: end ("reached", "touch", "timeout", "fault"), sim_seconds (of the step),
    substeps, sim_time (since reset). terminated is True when the physics faulted.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, urdf, render_mode=None, max_episode_steps=None, render_width=640,
                 render_height=480, package_paths=None, fixed_base=None, touch_links=None,
                 **config):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"CrawlerEnv: render_mode {render_mode!r} (only 'rgb_array')")
        robot = {"package_paths": package_paths, "fixed_base": fixed_base,
                 "touch_links": touch_links}
        self._env = _crawler._CrawlerEnv(str(urdf), config, robot, max_episode_steps)
        self.urdf = str(urdf)
        self.render_mode = render_mode
        self.max_episode_steps = self._env.max_episode_steps
        self._render_size = (render_width, render_height)
        self._renderer = None
        self._steps = 0
        self.observation_space = _box(self._env.observation_low, self._env.observation_high)
        self.action_space = _box(self._env.action_low, self._env.action_high)

    def reset(self, *, seed=None, options=None):
        """Starts an episode; (observation, info). The env is deterministic: the seed changes
        nothing but is accepted as Gymnasium's reset(seed=...) is."""
        obs = self._env.reset(seed)  # first: a bad seed is refused by the C++ side's rule
        if _gym is not None:
            super().reset(seed=seed)
        self._steps = 0
        if self._renderer is not None:
            self._renderer.reset_camera()
        return obs, {}

    def step(self, action):
        """(observation, reward, terminated, truncated, info)."""
        out = self._env.step(action)
        if self.max_episode_steps is not None:
            self._steps += 1
            if self._steps >= self.max_episode_steps:
                out = (out[0], out[1], out[2], True, out[4])
        return out

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            self._renderer = Renderer(self, *self._render_size)
        return self._renderer.render(self)

    def rollout(self, actions, seed=0):
        """Resets, then steps through actions (n x J) in one C++ loop; the rewards (n)."""
        return self._env.rollout(actions, seed)

    def close(self):
        self._renderer = None

    # Read-only state, for plotting and tests.
    sim_time = property(lambda self: self._env.sim_time)
    body_position = property(lambda self: self._env.body_position)
    joint_positions = property(lambda self: self._env.joint_positions)
    reward_unit = property(lambda self: self._env.reward_unit)

    def describe(self):
        return self._env.describe()


class Renderer:
    """Off-screen frames (OSMesa, no display) of a CrawlerEnv: render(env) returns an
    H x W x 3 uint8 array that owns its pixels (no copy). follow=True: the camera follows the
    body from the side; False: fixed where the body is at the first frame."""

    def __init__(self, env, width=640, height=480, samples=4, follow=True):
        self._env = env
        # the numbers as given: the C++ side applies the number rule (64.7 is refused, not
        # truncated by int())
        self._r = _crawler._Renderer(env._env, width, height, samples, bool(follow))

    def render(self, env=None):
        return self._r.render((env or self._env)._env)

    def reset_camera(self):
        self._r.reset_camera()


def _folder_arg(name, value):
    """A folder keyword: a str or os.PathLike naming something (not "")."""
    text = os.fspath(value)
    if not isinstance(text, str) or text == "":
        raise ValueError("train: %s= must name a folder (a non-empty str or path)" % name)
    return text


def train(method="ga-is", steps=30000, seed=0, urdf=None, toy=False, eval_every=1000,
          eval_episodes=10, eval_steps=20, env_config=None, threads=1, package_paths=None,
          fixed_base=None, touch_links=None, policy_class="sigmoid-gaussian", out=None,
          resume=False, force=False, progress=None, **settings):
    """Runs `crawler train`'s learner (a method of METHODS) for `steps` charged env steps on
    `urdf` (or the analytic toy task with toy=True). The method's settings are keyword
    arguments by name, as `crawler train`'s flags (population=30, episode_steps=20,
    sga_rate=0.01, ...; method_settings(method) lists them with their defaults); a setting the
    method does not have is a ValueError. Returns a TrainResult: .curve (dict of numpy arrays:
    env_steps, eval_mean, eval_std, ...), .best_parameters, .policy (a Policy), .best_value,
    .save_policy(path) (policy.json as `crawler train`). `threads` runs the episodes of a
    generation and of an evaluation at once (`crawler train --threads`): the same result for
    every value. package_paths, fixed_base and touch_links load the robot as CrawlerEnv's do;
    save_policy records them, as `crawler train` does. A run in which most episodes fault (the
    physics blew up) stops with PhysicsFault, as `crawler train` stops with exit 2.
    policy_class is `crawler train --policy-class`: "sigmoid-gaussian" (the paper's) or
    "periodic-gaussian" (gait-shaped, (6+T) J + 1 parameters).

    out=FOLDER keeps the run as `crawler train --out` does: FOLDER/checkpoint.bin, curve.csv
    and policy.json, written at every evaluation record and whenever the run stops, under the
    program's folder rules (a folder holding another run is refused unless resume=True, which
    continues it bit for bit with the same arguments, or force=True, which replaces it; a
    folder of the user's own is never cleared). progress, a callable, gets a dict (env_steps,
    budget, iteration, eval_mean, eval_std, best_value, ess_mean, faulted_episodes) at every
    evaluation record; an exception it raises stops the run, saved, and reaches the caller.
    Ctrl-C stops the run within one iteration with KeyboardInterrupt, the run saved in out."""
    robot = {"package_paths": package_paths, "fixed_base": fixed_base,
             "touch_links": touch_links}
    # the numbers as given: the C++ side applies the flags' rule and ranges (a float or bool for
    # an integer is refused, not truncated by int())
    return _crawler._train(method, steps, seed, "" if urdf is None else str(urdf),
                           bool(toy), dict(settings), eval_every, eval_episodes,
                           eval_steps, dict(env_config or {}), threads, robot,
                           str(policy_class), "" if out is None else _folder_arg("out", out),
                           bool(resume), bool(force), progress)


def method_settings(method):
    """The settings of `method` (one of METHODS) and their defaults, as a dict."""
    return _crawler._method_settings(method)