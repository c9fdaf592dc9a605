"""crawler: teach a simulated URDF robot to walk with a GA and importance sampling.

    import crawler
    with crawler.make("Crawler-v0") as env:          # robots/crawler.urdf, episodes of M = 20
        obs, info = env.reset(seed=0)
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

The environments follow Gymnasium's conventions, with or without gymnasium installed (when it
is, CrawlerEnv is a gymnasium.Env, VectorEnv a gymnasium.vector.VectorEnv, the spaces are
gymnasium Boxes and "Crawler-v0" is registered with gymnasium.make and make_vec):
- reset(seed=s) seeds env.np_random as Gymnasium does, and the env's spaces (seeds spawned from
  s), so action_space.sample() repeats after a seeded reset; space.seed(k) seeds a space alone;
- an episode is truncated after max_episode_steps decisions (default 20, the paper's M; None:
  never), and terminated only when the physics faulted or the robot fell over (max_tilt; the
  task has no goal state);
- actions outside the action box are clipped (clip_actions=True, info["clipped"]) or refused;
- render_mode "rgb_array" is the frame of the state now; "rgb_array_list" gives the frames at
  fixed simulated time, metadata["render_fps"] frames per simulated second (steps last 17 to
  150 ms of simulated time, so one frame per step is not a video);
- envs pickle by their constructor arguments (a fresh env with the same spec); a Policy with
  its class, sizes, parameters and generator.
VectorEnv(n) steps n envs at once in C++ threads (the GIL released); results bit for bit those
of n CrawlerEnvs. train() runs any learning method (METHODS) for a budget; Policy /
load_policy() read and write policy.json in the format of `crawler train`; Renderer gives frames
as H x W x 3 uint8 arrays. A relative path that does not exist from the current folder is looked
up in DATA_DIR (the installed share/crawler, or the source tree), as the program does.
Bad input raises ValueError (TypeError for an unknown keyword option) with a one-line message;
an integer keyword refuses a float or bool as `crawler train`'s flags refuse "1e3"; a file that
cannot be read or written raises OSError (FileNotFoundError, IsADirectoryError, ...). A train in
which most episodes fault raises PhysicsFault (a RuntimeError).
"""

import dataclasses as _dataclasses
import errno as _errno
import os
import os as _os
import stat as _stat

import numpy as _np

from ._crawler import (PhysicsFault, Policy, TrainResult, read_png, write_gif, write_png)
from ._crawler import load_policy as _load_policy
from . import _crawler

try:  # optional: the API has Gymnasium's shape either way
    import gymnasium as _gym
except ImportError:  # pragma: no cover - depends on the machine
    _gym = None

__all__ = ["Box", "CrawlerEnv", "DATA_DIR", "EnvSpec", "PhysicsFault", "Policy", "Renderer",
           "TrainResult", "VectorEnv", "data_path", "load_policy", "make", "train", "read_png",
           "write_png", "write_gif", "METHODS", "method_settings", "__version__"]

__version__ = _crawler._version
METHODS = tuple(_crawler._methods())


# ---- the data folder and input files ------------------------------------------------------

def _data_dir():
    # as the program's app/data_dir.cpp: PREFIX/share/crawler beside the installed module, else
    # the source tree the module was built from
    here = _os.path.dirname(_os.path.abspath(__file__))
    installed = _os.path.normpath(_os.path.join(here, _crawler._data_from_module))
    if _os.path.isdir(_os.path.join(installed, "robots")):
        return installed
    return _crawler._source_data_dir


DATA_DIR = _data_dir()
"""The folder of the robots/ and assets/ the program reads: PREFIX/share/crawler when the module
is installed (CMake's crawler_DATA_DIR), else the source tree it was built from."""


def data_path(path):
    """`path` as the program resolves a file it is given: as it is when it exists from the
    current folder (or is absolute), else DATA_DIR/path when that exists, else unchanged."""
    path = _os.fspath(path)
    if not path or _os.path.exists(path) or _os.path.isabs(path):
        return path
    shipped = _os.path.join(DATA_DIR, path)
    return shipped if _os.path.exists(shipped) else path


def _input_file(where, path):
    """data_path(path), checked to be a readable regular file: the OSError of its errno
    (FileNotFoundError, PermissionError, IsADirectoryError) naming `where` and the file."""
    path = data_path(path)
    try:
        st = _os.stat(path)
        if _stat.S_ISDIR(st.st_mode):
            raise OSError(_errno.EISDIR, "is a folder, not a file")
        if not _stat.S_ISREG(st.st_mode):  # not opened: a FIFO would block
            raise OSError(_errno.EINVAL, "not a regular file (a FIFO, a device or a socket)")
        _os.close(_os.open(path, _os.O_RDONLY))
    except OSError as e:
        raise OSError(e.errno, f"{where}: {e.strerror}", path) from None
    return path


def load_policy(path):
    """Reads a policy.json (crawler train's format); a relative path is looked up as the
    program does (data_path). A file that cannot be read is an OSError."""
    return _load_policy(_input_file("load_policy", path))


load_policy.__doc__ = _load_policy.__doc__ or load_policy.__doc__


# ---- seeding and spaces -------------------------------------------------------------------

def _np_random(seed=None):
    """Gymnasium's seeding.np_random: a PCG64 Generator of SeedSequence(seed) and its entropy."""
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, (int, _np.integer))
                             or seed < 0):
        raise ValueError(f"seed must be None or an int >= 0, not {seed!r}")
    seq = _np.random.SeedSequence(None if seed is None else int(seed))
    return _np.random.Generator(_np.random.PCG64(seq)), seq.entropy


def _spawned_seeds(seed, n):
    """n seeds for the spaces, independent of np_random's stream (SeedSequence(seed).spawn)."""
    return [int(c.generate_state(1, _np.uint64)[0])
            for c in _np.random.SeedSequence(int(seed)).spawn(n)]


class Box:
    """A box of float64 arrays, low <= x <= high: Gymnasium's Box where gymnasium is absent
    (seed(), np_random, sample() draw as gymnasium's Box does for a bounded float box)."""

    def __init__(self, low, high, shape=None, dtype=_np.float64, seed=None):
        self.dtype = _np.dtype(dtype)
        self.low = _np.array(low, dtype=self.dtype)
        self.high = _np.array(high, dtype=self.dtype)
        self.shape = tuple(shape) if shape is not None else self.low.shape
        self._np_random = None
        if seed is not None:
            self.seed(seed)

    def seed(self, seed=None):
        """Seeds the generator of sample(); [the seed used]."""
        self._np_random, used = _np_random(seed)
        return [used]

    @property
    def np_random(self):
        if self._np_random is None:
            self.seed()
        return self._np_random

    def sample(self, mask=None, probability=None):
        if mask is not None or probability is not None:
            raise ValueError("Box.sample: a Box takes no mask or probability")
        return self.np_random.uniform(self.low, self.high, size=self.shape).astype(self.dtype)

    def contains(self, x):
        x = _np.asarray(x)
        return (x.shape == self.shape and bool(_np.all(x >= self.low))
                and bool(_np.all(x <= self.high)))

    __contains__ = contains

    def is_bounded(self, manner="both"):
        return bool(_np.all(_np.isfinite(self.low)) and _np.all(_np.isfinite(self.high)))

    def __eq__(self, other):
        return (isinstance(other, Box) and self.shape == other.shape
                and _np.array_equal(self.low, other.low) and _np.array_equal(self.high, other.high))

    def __repr__(self):
        return f"Box({self.low.tolist()}, {self.high.tolist()}, {self.shape}, {self.dtype})"


def _box(low, high):
    if _gym is not None:
        return _gym.spaces.Box(low=low, high=high, dtype=_np.float64)
    return Box(low, high)


def _batched_box(low, high, n):
    return _box(_np.tile(low, (n, 1)), _np.tile(high, (n, 1)))


# ---- specs and the registered id ----------------------------------------------------------

@_dataclasses.dataclass
class EnvSpec:
    """How to make an env again (Gymnasium's EnvSpec where gymnasium is absent; with it, specs
    are gymnasium.envs.registration.EnvSpec). kwargs are the constructor's arguments."""
    id: str
    entry_point: object = None
    reward_threshold: object = None
    nondeterministic: bool = False
    max_episode_steps: object = None
    order_enforce: bool = True
    disable_env_checker: bool = False
    kwargs: dict = _dataclasses.field(default_factory=dict)
    additional_wrappers: tuple = ()
    vector_entry_point: object = None

    def make(self, **kwargs):
        return make(self.id, **{**self.kwargs, **kwargs})


def _spec(**fields):
    if _gym is not None:
        return _gym.envs.registration.EnvSpec(**fields)
    return EnvSpec(**fields)


ENV_ID = "Crawler-v0"
_DEFAULT_URDF = "robots/crawler.urdf"  # the paper's robot (data_path finds it)
PAPER_EPISODE_STEPS = 20  # M, the paper's episode length (decisions)


def make(id, **kwargs):
    """crawler.make("Crawler-v0", **kwargs): a CrawlerEnv (the paper's robot unless urdf= says
    otherwise; kwargs are CrawlerEnv's). Unlike gymnasium.make it adds no wrapper: the env
    truncates its episodes itself (max_episode_steps, default 20)."""
    if id != ENV_ID:
        raise ValueError(f"make: unknown env id {id!r} (known: {ENV_ID!r})")
    return CrawlerEnv(**kwargs)


def _gymnasium_env(**kwargs):
    """gymnasium.make's entry point for Crawler-v0: the registration's max_episode_steps (20)
    becomes gymnasium's TimeLimit, so the env's own limit is off unless given."""
    kwargs.setdefault("max_episode_steps", None)
    return CrawlerEnv(**kwargs)


def _register_with_gymnasium(gym):
    registry = getattr(getattr(gym, "envs", None), "registry", None) or getattr(gym, "registry", {})
    if ENV_ID in registry:  # a reload of this module: gymnasium would warn about overriding it
        return
    gym.register(id=ENV_ID, entry_point="crawler:_gymnasium_env",
                 vector_entry_point="crawler:VectorEnv",
                 max_episode_steps=PAPER_EPISODE_STEPS, kwargs={"urdf": _DEFAULT_URDF})


def _restore(cls, kwargs, spec):
    env = cls(**kwargs)
    env.spec = spec
    return env


def _robot(package_paths, fixed_base, touch_links):
    if package_paths is not None:
        package_paths = [_os.path.abspath(p) for p in package_paths]
    return {"package_paths": package_paths, "fixed_base": fixed_base, "touch_links": touch_links}


# ---- environments -------------------------------------------------------------------------

_EnvBase = _gym.Env if _gym is not None else object


class CrawlerEnv(_EnvBase):
    """A URDF robot in Bullet (any URDF; default the paper's robots/crawler.urdf): observation =
    joint angles in [0,1] then touch bits, action = servo targets in [0,1]. A step runs until
    the servos reach their targets, a touch bit changes or 1 s passes; reward = forward travel
    [cm/step].

    max_episode_steps: truncated is True at that many decisions since the reset (default 20,
    the paper's M; None: never). terminated is True when the physics faulted (the state blew
    up: info["fault"] says what) or, with max_tilt set, the robot fell over (info "end" is
    "fell" and that step's reward 0); step() then refuses until reset(). Nothing else
    terminates, as the task has no goal state. clip_actions: True (default) clips an action
    outside the box into it, as `crawler train`'s env clamps its servo targets (a Gaussian
    policy's actions work unchanged; info["clipped"] tells), False refuses it with ValueError.
    config: the fields of the C++ CrawlerEnvConfig (physics_hz, step_timeout, reward=
    "displacement"|"speed"|"reach", reach_link, reach_x, ...); package_paths, fixed_base
    (None: from the URDF) and touch_links load the robot as `crawler train`'s --package-path,
    --fixed-base/--floating-base and --touch-link do. A relative urdf is found as the program
    finds it (data_path). render_mode "rgb_array": render() is the frame of the state now;
    "rgb_array_list": render() is the frames since the reset or the last render(), taken at
    fixed simulated time, render_fps per simulated second (metadata["render_fps"]).
    info of a step: end ("reached", "touch", "timeout", "fault", "fell"), sim_seconds (of the
    step), substeps, sim_time (since reset), clipped, and fault (when it faulted).
    Pickling (and copy.deepcopy) makes a fresh env from the same constructor arguments, with
    the same spec: it must be reset before stepping.
    """

    metadata = {"render_modes": ["rgb_array", "rgb_array_list"], "render_fps": 30}

    def __init__(self, urdf=_DEFAULT_URDF, render_mode=None, max_episode_steps=PAPER_EPISODE_STEPS,
                 render_width=640, render_height=480, package_paths=None, fixed_base=None,
                 touch_links=None, clip_actions=True, render_fps=30, **config):
        if render_mode not in (None, "rgb_array", "rgb_array_list"):
            raise ValueError(f"CrawlerEnv: render_mode {render_mode!r} (only None, 'rgb_array' or "
                             "'rgb_array_list')")
        if not isinstance(clip_actions, bool):
            raise ValueError(f"CrawlerEnv: clip_actions must be True or False, not {clip_actions!r}")
        if (isinstance(render_fps, bool) or not isinstance(render_fps, (int, float))
                or not 0 < render_fps <= 1000):
            raise ValueError(f"CrawlerEnv: render_fps must be a number in (0, 1000], not "
                             f"{render_fps!r}")
        path = _os.path.abspath(_input_file("CrawlerEnv: urdf", urdf))
        robot = _robot(package_paths, fixed_base, touch_links)
        self._env = _crawler._CrawlerEnv(
            path, config, robot, max_episode_steps, clip_actions,
            render_fps if render_mode == "rgb_array_list" else None)
        self._kwargs = dict(urdf=path, render_mode=render_mode,
                            max_episode_steps=max_episode_steps, render_width=render_width,
                            render_height=render_height, clip_actions=clip_actions,
                            render_fps=render_fps, **robot, **config)
        self.urdf = path
        self.render_mode = render_mode
        self.max_episode_steps = self._env.max_episode_steps
        self.clip_actions = clip_actions
        # honest: frames at fixed simulated time only in rgb_array_list; rgb_array has one
        # frame per call, and steps last from 17 to 150 ms of simulated time
        self.metadata = dict(type(self).metadata,
                             render_fps=render_fps if render_mode == "rgb_array_list" else None)
        self._render_size = (render_width, render_height)
        self._renderer = None
        self._np_random = None
        self._np_random_seed = None
        self.observation_space = _box(self._env.observation_low, self._env.observation_high)
        self.action_space = _box(self._env.action_low, self._env.action_high)
        self.spec = _spec(id=ENV_ID, entry_point="crawler:CrawlerEnv",
                          max_episode_steps=self.max_episode_steps, kwargs=dict(self._kwargs))

    # Gymnasium's Env attributes (gymnasium.Env has them too; these work without it)
    @property
    def np_random(self):
        """The env's generator (Gymnasium's): seeded by reset(seed=...), else from entropy."""
        if self._np_random is None:
            self._np_random, self._np_random_seed = _np_random()
        return self._np_random

    @np_random.setter
    def np_random(self, value):
        self._np_random, self._np_random_seed = value, -1

    @property
    def np_random_seed(self):
        if self._np_random_seed is None:
            self._np_random, self._np_random_seed = _np_random()
        return self._np_random_seed

    @property
    def unwrapped(self):
        return self

    def reset(self, *, seed=None, options=None):
        """Starts an episode; (observation, info). The dynamics are deterministic (the seed
        changes no episode); a seed reseeds np_random (Gymnasium's seeding) and the
        observation and action spaces (seeds spawned from it); None leaves them as they are."""
        obs = self._env.reset(seed)  # first: a bad seed is refused by the C++ side's rule
        if seed is not None:
            self._np_random, self._np_random_seed = _np_random(seed)
            action_seed, observation_seed = _spawned_seeds(seed, 2)
            self.action_space.seed(action_seed)
            self.observation_space.seed(observation_seed)
        if self._renderer is not None:
            self._renderer.reset_camera()
        return obs, {}

    def step(self, action):
        """(observation, reward, terminated, truncated, info)."""
        return self._env.step(action)

    @property
    def elapsed_steps(self):
        """Decisions since the reset (the t of Policy.mean(obs, t))."""
        return self._env.elapsed_steps

    def render(self):
        if self.render_mode is None:
            return None
        if self._renderer is None:
            self._renderer = Renderer(self, *self._render_size)
        if self.render_mode == "rgb_array_list":
            return self._renderer._r.render_frames(self._env)
        return self._renderer.render(self)

    def rollout(self, actions, seed=0):
        """Resets, then steps through actions (n x J) in one C++ loop, the project's episode
        loop: the rewards, n of them, or fewer when the physics faults or the robot falls (the
        episode ends at that step and, as every faulted or fallen episode, is worth 0: its
        rewards are all 0)."""
        return self._env.rollout(actions, seed)

    def close(self):
        """Drops the renderer (idempotent; the env can still be used)."""
        self._renderer = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __reduce__(self):
        return (_restore, (type(self), self._kwargs, self.spec))

    def __str__(self):
        return f"<CrawlerEnv<{self.spec.id}> {self.urdf}>" if self.spec else "<CrawlerEnv>"

    # Read-only state, for plotting and tests.
    sim_time = property(lambda self: self._env.sim_time)
    body_position = property(lambda self: self._env.body_position)
    joint_positions = property(lambda self: self._env.joint_positions)
    reward_unit = property(lambda self: self._env.reward_unit)

    def describe(self):
        return self._env.describe()


_gymnasium_env.metadata = CrawlerEnv.metadata  # gymnasium.make reads the render modes here

_STEP_ENDS = _np.array(list(_crawler._step_ends) + [None], dtype=object)  # by code; -1: None
_FAULT = list(_crawler._step_ends).index("fault")

_VectorBase = object
if _gym is not None and hasattr(_gym, "vector") and hasattr(_gym.vector, "VectorEnv"):
    _VectorBase = _gym.vector.VectorEnv


def _autoreset_mode(name):
    mode_enum = getattr(getattr(_gym, "vector", None), "AutoresetMode", None) if _gym else None
    if mode_enum is not None:  # gymnasium >= 1.1: the enum its wrappers compare with
        return mode_enum.NEXT_STEP if name == "next_step" else mode_enum.SAME_STEP
    return name


class VectorEnv(_VectorBase):
    """num_envs CrawlerEnvs of one robot stepped at once: Gymnasium's vector API. step() runs
    every env's step in C++ on `threads` threads (None: min(num_envs, cores)) with the GIL
    released; env i gives, bit for bit, what a CrawlerEnv reset with seed s + i and given
    actions[i] gives (same rules: max_episode_steps, clip_actions, terminated = fault).

    reset(seed=s) resets env i with s + i (a list: one seed each) and seeds np_random and the
    spaces as CrawlerEnv.reset does; (observations (n, S), infos {}). step(actions (n, J)) ->
    observations (n, S), rewards (n,), terminated (n,), truncated (n,) numpy arrays and infos,
    a dict of arrays with a boolean mask "_key" per key (Gymnasium's layout). autoreset_mode:
    "next_step" (Gymnasium 1.x's default): an env whose episode ended is reset by the next
    step() (observation of the reset, reward 0, no info, its action ignored); "same_step"
    (Gymnasium 0.29): reset in the step that ended it, the last observation and info in
    infos["final_observation"] and infos["final_info"]. No rendering.

    The asynchronous API (EnvPool's): async_reset(seed=) resets as reset() does and queues the
    reset observations; send(actions, env_id) queues steps of those envs (actions
    (len(env_id), J); env_id None: every env) and returns at once; recv() waits for the first
    batch_size results to finish, whichever envs they are (obs (batch_size, S), rewards,
    terminated, truncated, infos with infos["env_id"] naming them). With batch_size < num_envs
    the threads never wait for the slowest env of a call, so they go past step()'s lockstep
    bound; each env still gives, bit for bit, what step() would give it for the same actions,
    only the order in which envs return depends on timing. An env sent (or reset) must be
    received before it is sent again; step()/reset() and send()/recv() do not mix (each
    refuses while the other has results outstanding)."""

    def __init__(self, num_envs, urdf=_DEFAULT_URDF, max_episode_steps=PAPER_EPISODE_STEPS,
                 clip_actions=True, threads=None, autoreset_mode="next_step", package_paths=None,
                 fixed_base=None, touch_links=None, batch_size=None, **config):
        if not isinstance(clip_actions, bool):
            raise ValueError(f"VectorEnv: clip_actions must be True or False, not {clip_actions!r}")
        if not isinstance(autoreset_mode, str):  # gymnasium's AutoresetMode
            autoreset_mode = {"NextStep": "next_step", "SameStep": "same_step"}.get(
                getattr(autoreset_mode, "value", None), repr(autoreset_mode))
        path = _os.path.abspath(_input_file("VectorEnv: urdf", urdf))
        robot = _robot(package_paths, fixed_base, touch_links)
        self._v = _crawler._VectorEnv(path, config, robot, max_episode_steps, clip_actions,
                                      num_envs, threads, str(autoreset_mode), batch_size)
        self._kwargs = dict(num_envs=num_envs, urdf=path, max_episode_steps=max_episode_steps,
                            clip_actions=clip_actions, threads=threads,
                            autoreset_mode=autoreset_mode, batch_size=batch_size, **robot, **config)
        self.num_envs = self._v.num_envs
        self.threads = self._v.threads
        self.batch_size = self._v.batch_size
        self.urdf = path
        self.max_episode_steps = self._v.max_episode_steps
        self.autoreset_mode = autoreset_mode
        self.metadata = {"autoreset_mode": _autoreset_mode(autoreset_mode)}
        self.render_mode = None
        self.closed = False
        self.single_observation_space = _box(self._v.observation_low, self._v.observation_high)
        self.single_action_space = _box(self._v.action_low, self._v.action_high)
        self.observation_space = _batched_box(self._v.observation_low, self._v.observation_high,
                                              self.num_envs)
        self.action_space = _batched_box(self._v.action_low, self._v.action_high, self.num_envs)
        self._np_random = None
        self._np_random_seed = None
        kwargs = dict(self._kwargs)
        kwargs.pop("num_envs")
        self.spec = _spec(id=ENV_ID, entry_point="crawler:CrawlerEnv",
                          vector_entry_point="crawler:VectorEnv",
                          max_episode_steps=self.max_episode_steps,
                          kwargs=dict(kwargs, num_envs=self.num_envs))

    np_random = CrawlerEnv.np_random
    np_random_seed = CrawlerEnv.np_random_seed
    unwrapped = CrawlerEnv.unwrapped

    def reset(self, *, seed=None, options=None):
        obs = self._v.reset(seed)  # first: the C++ side checks the seeds (the number rule)
        self._seed(seed)
        return obs, {}

    def _seed(self, seed):
        if seed is not None and not isinstance(seed, (list, tuple)):
            self._np_random, self._np_random_seed = _np_random(int(seed))
            s = _spawned_seeds(int(seed), 4)
            self.action_space.seed(s[0])
            self.observation_space.seed(s[1])
            self.single_action_space.seed(s[2])
            self.single_observation_space.seed(s[3])

    def step(self, actions):
        obs, rewards, terminated, truncated, c = self._v.step(actions)
        return obs, rewards, terminated, truncated, self._infos(c)

    def async_reset(self, *, seed=None, options=None):
        self._v.async_reset(seed)
        self._seed(seed)

    def send(self, actions, env_id=None):
        ids = range(self.num_envs) if env_id is None else _np.atleast_1d(env_id).tolist()
        if _np.ndim(actions) == 1 and len(ids) == 1:  # one env's action
            actions = _np.asarray(actions)[None]
        self._v.send(actions, ids)

    def recv(self):
        obs, rewards, terminated, truncated, c = self._v.recv()
        infos = self._infos(c)
        infos["env_id"] = c["env_id"]
        return obs, rewards, terminated, truncated, infos

    def collect(self, policy, steps):
        """`steps` calls of every env, each env's action from `policy(obs, env_id)`.

        The same as `steps` calls of `step()` with each env's action from the policy (the same
        autoreset, clipping and refusals; each env gives the same bits), but env i runs on
        worker thread i % threads from start to end: the policy is called on that thread (with
        the GIL; calls for different envs may come in any order), the step runs with the GIL
        released, so no env waits for another or for Python. A policy that draws random
        numbers should draw them per env (e.g. one generator per env_id) for runs that repeat.

        Returns (obs, actions, rewards, terminated, truncated, infos): obs (steps + 1,
        num_envs, S), obs[0] the observations before the first call and obs[t + 1] what call
        t returned; actions (steps, num_envs, J) as the policy gave them; rewards, terminated,
        truncated (steps, num_envs); infos: step()'s per-env columns (stepped, end,
        sim_seconds, substeps, sim_time, clipped, ended, fault, final_observation), each with
        the steps axis first. An exception in the policy, a refused action or Ctrl-C stops
        every env after its current call and is raised; the envs keep the steps they made.
        While it runs, the env's other calls (from the policy or another thread) raise
        ValueError instead of waiting for it.
        """
        obs, actions, c = self._v.collect(policy, steps)
        return obs, actions, c.pop("rewards"), c.pop("terminated"), c.pop("truncated"), c

    def _infos(self, c):
        # Gymnasium's _add_info: a key per info entry, its values in an array (numbers) or an
        # object array (text), and "_key" True where an env's info had it (one row per env of
        # the call: num_envs for step(), batch_size for recv())
        stepped = c["stepped"]
        rows = len(stepped)
        faulted = stepped & (c["end"] == _FAULT)
        infos = {}
        if self.autoreset_mode == "same_step":
            ended = c["ended"]
            here = stepped & ~ended  # an env reset in this step reports its (empty) reset info
            if ended.any():
                final_obs = _np.full(rows, None, dtype=object)
                final_info = _np.full(rows, None, dtype=object)
                for i in _np.flatnonzero(ended):
                    final_obs[i] = c["final_observation"][i].copy()
                    final_info[i] = {"end": _STEP_ENDS[c["end"][i]],
                                     "sim_seconds": float(c["sim_seconds"][i]),
                                     "substeps": int(c["substeps"][i]),
                                     "sim_time": float(c["sim_time"][i]),
                                     "clipped": bool(c["clipped"][i])}
                    if faulted[i]:
                        final_info[i]["fault"] = c["fault"][i]
                infos.update(final_observation=final_obs, _final_observation=ended.copy(),
                             final_info=final_info, _final_info=ended.copy())
        else:
            here = stepped
        if not here.any():
            return infos
        everywhere = bool(here.all())
        for k in ("end", "sim_seconds", "substeps", "sim_time", "clipped"):
            v = _STEP_ENDS[c["end"]] if k == "end" else c[k]  # code -1 (no step): None
            if not everywhere:
                v = _np.where(here, v, None if k == "end" else 0).astype(v.dtype)
            infos[k] = v
            infos["_" + k] = here.copy()
        if (faulted & here).any():
            fault = _np.full(rows, None, dtype=object)
            for i in _np.flatnonzero(faulted & here):
                fault[i] = c["fault"][i]
            infos["fault"], infos["_fault"] = fault, faulted & here
        return infos

    def render(self):
        return None

    def close(self, **kwargs):
        self.closed = True

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False

    def __reduce__(self):
        return (_restore, (type(self), self._kwargs, self.spec))

    def __str__(self):
        return f"VectorEnv({self.spec.id}, num_envs={self.num_envs})"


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
    policy_class is `crawler train --policy-class`: "sigmoid-gaussian" (the paper's),
    "periodic-gaussian" (gait-shaped, (6+T) J + 1 parameters) or "periodic-gaussian-fine" (the
    same with action noise sigma in (0.03, 0.08)).

    out=FOLDER keeps the run as `crawler train --out` does: FOLDER/checkpoint.bin, curve.csv
    and policy.json, written at every evaluation record and whenever the run stops, under the
    program's folder rules (a folder holding another run is refused unless resume=True, which
    continues it bit for bit with the same arguments, or force=True, which replaces it; a
    folder of the user's own is never cleared). progress, a callable, gets a dict (env_steps,
    budget, iteration, eval_mean, eval_std, best_value, ess_mean, faulted_episodes,
    fell_episodes) at every evaluation record; an exception it raises stops the run, saved,
    and reaches the caller.
    Ctrl-C stops the run within one iteration with KeyboardInterrupt, the run saved in out."""
    robot = {"package_paths": package_paths, "fixed_base": fixed_base,
             "touch_links": touch_links}
    # the numbers as given: the C++ side applies the flags' rule and ranges (a float or bool for
    # an integer is refused, not truncated by int())
    # the URDF as the program finds it (data_path), a missing or unreadable one an OSError
    return _crawler._train(method, steps, seed,
                           "" if urdf is None else _input_file("train: urdf", urdf),
                           bool(toy), dict(settings), eval_every, eval_episodes,
                           eval_steps, dict(env_config or {}), threads, robot,
                           str(policy_class), "" if out is None else _folder_arg("out", out),
                           bool(resume), bool(force), progress)


def method_settings(method):
    """The settings of `method` (one of METHODS) and their defaults, as a dict."""
    return _crawler._method_settings(method)


if _gym is not None:
    _register_with_gymnasium(_gym)
