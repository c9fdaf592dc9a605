"""Gymnasium's conventions (issue 25 item 1), with or without gymnasium installed: seeding,
spaces, truncation at the paper's M, the terminated rule, out-of-box actions, honest render
metadata, spec / unwrapped / context manager, pickling, make and registration (with a stand-in
gymnasium module in a child interpreter, as Debian 12 has none), the data folder, file errors,
Policy's generator."""
import copy
import os
import pickle
import re
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import crawler

URDF = "robots/crawler.urdf"
ROOT = os.getcwd()  # ctest runs pytest from the repository root
TMP = os.environ.get("CRAWLER_TEST_TMP", "/tmp/crawler-python-test")


def gymnasium_np_random(seed):
    # gymnasium.utils.seeding.np_random(seed)
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))


def test_reset_seed_seeds_np_random_and_the_spaces():
    a, b = crawler.CrawlerEnv(URDF), crawler.CrawlerEnv(URDF)
    a.reset(seed=3)
    b.reset(seed=3)
    assert a.np_random.random() == gymnasium_np_random(3).random()
    assert a.np_random_seed == 3
    draws = [a.action_space.sample() for _ in range(3)]
    for d in draws:
        np.testing.assert_array_equal(d, b.action_space.sample())
        assert a.action_space.contains(d)
    np.testing.assert_array_equal(a.observation_space.sample(), b.observation_space.sample())
    b.reset(seed=4)  # another seed, other actions
    assert not np.array_equal(draws[0], b.action_space.sample())
    b.reset(seed=3)
    b.reset()  # None leaves the generators where they are
    np.testing.assert_array_equal(b.action_space.sample(), draws[0])
    b.action_space.seed(11)  # a space seeded alone
    x = b.action_space.sample()
    b.action_space.seed(11)
    np.testing.assert_array_equal(b.action_space.sample(), x)


def test_box_samples_as_gymnasiums_box():
    if crawler._gym is not None:
        pytest.skip("the spaces are gymnasium's own Boxes")
    box = crawler.Box([0.0, -1.0], [1.0, 1.0])
    assert box.seed(7) == [7]
    np.testing.assert_array_equal(box.sample(), gymnasium_np_random(7).uniform([0, -1], [1, 1]))
    with pytest.raises(ValueError, match="mask"):
        box.sample(np.random.default_rng(0))


def test_episodes_truncate_at_the_papers_M_by_default():
    env = crawler.CrawlerEnv(URDF)
    assert env.max_episode_steps == 20 == env.spec.max_episode_steps
    env.reset(seed=0)
    flags = [env.step([i % 2, 1 - i % 2])[3] for i in range(21)]
    assert flags == [False] * 19 + [True, True]  # as Gymnasium's TimeLimit, after it too
    assert env.elapsed_steps == 21
    env.reset(seed=0)
    assert env.elapsed_steps == 0
    unlimited = crawler.CrawlerEnv(URDF, max_episode_steps=None)
    unlimited.reset(seed=0)
    assert not any(unlimited.step([0.5, 0.5])[3] for _ in range(25))


def test_terminated_is_a_physics_fault_and_ends_the_episode():
    from test_learn import exploding_urdf
    env = crawler.CrawlerEnv(exploding_urdf(), max_episode_steps=None)
    env.reset(seed=0)
    for _ in range(50):
        obs, reward, terminated, truncated, info = env.step(env.action_space.high)
        if terminated:
            break
        assert info["end"] != "fault"
    assert terminated and info["end"] == "fault" and info["fault"]
    with pytest.raises(ValueError, match="terminated"):
        env.step(env.action_space.low)
    env.reset(seed=0)
    env.step(env.action_space.low)  # a reset starts a new episode


def test_a_fall_terminates_the_episode_with_reward_0_and_is_no_fault():
    # max_tilt 1 degree: swinging the crawler's arm end to end rocks its body past it
    env = crawler.CrawlerEnv(URDF, max_episode_steps=None, max_tilt=1.0)
    free = crawler.CrawlerEnv(URDF, max_episode_steps=None)
    env.reset(seed=0)
    free.reset(seed=0)
    for k in range(40):
        a = env.action_space.high if k % 2 else env.action_space.low
        obs, reward, terminated, truncated, info = env.step(a)
        free_reward = free.step(a)[1]
        if terminated:
            break
        assert info["end"] != "fell" and reward == free_reward
    assert terminated and info["end"] == "fell" and reward == 0.0 and "fault" not in info
    with pytest.raises(ValueError, match="a fall"):
        env.step(env.action_space.low)
    env.reset(seed=0)
    assert not env.step(env.action_space.low)[2]  # a reset starts a new episode
    # rollout(), the episode loop: the same fall ends it at the same step, and step() refuses
    actions = np.array([env.action_space.high if k % 2 else env.action_space.low
                        for k in range(40)])
    rewards = env.rollout(actions, seed=0)
    assert len(rewards) == k + 1 and not rewards.any()
    with pytest.raises(ValueError, match="a fall"):
        env.step(env.action_space.low)


def test_out_of_box_actions_are_clipped_or_refused():
    clipping = crawler.CrawlerEnv(URDF)
    clipping.reset(seed=0)
    inside = crawler.CrawlerEnv(URDF)
    inside.reset(seed=0)
    o1, r1, *_, info = clipping.step([1.7, -0.3])
    o2, r2, *_, info2 = inside.step([1.0, 0.0])
    np.testing.assert_array_equal(o1, o2)
    assert r1 == r2 and info["clipped"] is True and info2["clipped"] is False
    strict = crawler.CrawlerEnv(URDF, clip_actions=False)
    strict.reset(seed=0)
    with pytest.raises(ValueError) as e:
        strict.step([0.5, 1.25])
    assert str(e.value) == ("CrawlerEnv.step: action component 1 = 1.25 is outside the action "
                            "space [0, 1] (clip_actions=False refuses it; True clips it)")
    strict.step([0.5, 1.0])
    with pytest.raises(ValueError, match="clip_actions must be True or False"):
        crawler.CrawlerEnv(URDF, clip_actions="yes")


def test_render_fps_is_honest():
    # rgb_array_list: frames at fixed simulated time, metadata's rate; rgb_array: one frame per
    # call of a step of 17-150 ms, so no frame rate is claimed
    env = crawler.CrawlerEnv(URDF, render_mode="rgb_array_list", render_width=32,
                             render_height=24, render_fps=20)
    assert env.metadata["render_fps"] == 20
    env.reset(seed=0)
    for a in [[1, 0], [1, 1], [0, 1], [0, 0]]:
        env.step(a)
    frames = env.render()
    assert len(frames) == 1 + int(env.sim_time * 20 + 1e-6)  # the reset's frame and 1 per 50 ms
    assert frames[0].shape == (24, 32, 3) and frames[0].dtype == np.uint8
    assert env.render() == []  # taken
    assert crawler.CrawlerEnv(URDF, render_mode="rgb_array").metadata["render_fps"] is None
    with pytest.raises(ValueError, match="render_fps must be a number in"):
        crawler.CrawlerEnv(URDF, render_fps=0)


def test_make_spec_unwrapped_and_context_manager():
    with crawler.make("Crawler-v0", max_episode_steps=5) as env:
        assert env.unwrapped is env
        assert env.spec.id == "Crawler-v0" and env.spec.max_episode_steps == 5
        assert env.spec.kwargs["urdf"] == os.path.join(crawler.DATA_DIR, URDF)
        again = env.spec.make()
        assert again.max_episode_steps == 5 and again.spec == env.spec
        env.reset(seed=0)
    with pytest.raises(ValueError, match="unknown env id 'Crawler-v9'"):
        crawler.make("Crawler-v9")


def test_env_pickles_as_a_fresh_env_with_the_same_spec():
    env = crawler.CrawlerEnv(URDF, max_episode_steps=7, physics_hz=120.0, touch_links=["forearm"])
    env.reset(seed=0)
    steps = [env.step([1, 0])[:2] for _ in range(3)]
    for other in (pickle.loads(pickle.dumps(env)), copy.deepcopy(env)):
        assert other.spec == env.spec and other.max_episode_steps == 7
        assert "120" in other.describe() and other.observation_space.shape == (4,)
        with pytest.raises(ValueError, match="reset"):  # fresh: not where env is
            other.step([1, 0])
        other.reset(seed=0)
        for o, r in steps:
            o2, r2 = other.step([1, 0])[:2]
            np.testing.assert_array_equal(o, o2)
            assert r == r2


@pytest.mark.parametrize("policy_class", ["sigmoid-gaussian", "periodic-gaussian"])
def test_policy_pickles_with_its_class_sizes_parameters_and_generator(policy_class, tmp_path):
    p = crawler.Policy(3, 2, policy_class=policy_class)
    p = crawler.Policy(3, 2, np.linspace(-1.3, 0.7, len(p.parameters)), policy_class=policy_class)
    p.seed(9)
    x = np.array([0.2, 0.6, 1.0])
    p.sample(x)
    q = pickle.loads(pickle.dumps(p))
    assert (q.policy_class, q.observation_size, q.action_size) == (policy_class, 3, 2)
    np.testing.assert_array_equal(q.parameters, p.parameters)  # exact
    np.testing.assert_array_equal(q.mean(x, t=3), p.mean(x, t=3))
    np.testing.assert_array_equal(q.sample(x, t=1), p.sample(x, t=1))  # the same stream on


def test_policy_sample_keeps_a_seedable_generator():
    p = crawler.Policy(3, 2, np.linspace(-1, 1, 14))
    x = [0.5, 0.5, 0.0]
    first = [p.sample(x) for _ in range(3)]
    assert not np.array_equal(first[0], first[1])  # no seed: the generator moves on
    p.seed(0)  # the generator starts at seed 0
    for a in first:
        np.testing.assert_array_equal(p.sample(x), a)
    p.seed(5)
    a = p.sample(x)
    np.testing.assert_array_equal(p.sample(x, seed=2), p.sample(x, seed=2))  # its own generator
    p.seed(5)
    np.testing.assert_array_equal(p.sample(x), a)
    with pytest.raises(ValueError, match="Policy.seed: seed must be in"):
        p.seed(-1)


def test_data_dir_version_and_relative_paths_from_any_folder(tmp_path):
    assert os.path.isfile(os.path.join(crawler.DATA_DIR, URDF))
    assert os.path.isdir(os.path.join(crawler.DATA_DIR, "assets", "policies"))
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        version = re.search(r"project\(crawler VERSION ([0-9.]+)", f.read()).group(1)
    assert crawler.__version__ == version
    old = os.getcwd()
    os.chdir(tmp_path)  # no robots/ here: found in DATA_DIR, as `crawler train --urdf` finds it
    try:
        env = crawler.CrawlerEnv(URDF)
        assert env.urdf == os.path.join(crawler.DATA_DIR, URDF)
        assert crawler.load_policy("assets/policies/crawler-ceiling.json").action_size == 2
        assert crawler.data_path("robots/none.urdf") == "robots/none.urdf"
    finally:
        os.chdir(old)


def test_file_errors_are_os_errors(tmp_path):
    with pytest.raises(FileNotFoundError) as e:
        crawler.load_policy("missing.json")
    assert e.value.filename == "missing.json" and "load_policy" in str(e.value)
    with pytest.raises(FileNotFoundError) as e:
        crawler.CrawlerEnv("no/such.urdf")
    assert e.value.filename == "no/such.urdf" and "CrawlerEnv: urdf" in str(e.value)
    with pytest.raises(IsADirectoryError):
        crawler.load_policy(str(tmp_path))
    with pytest.raises(OSError, match="no/such/dir"):
        crawler.write_png("no/such/dir/x.png", np.zeros((4, 4, 3), np.uint8))
    with pytest.raises(OSError, match="no/such/dir"):
        crawler.Policy(3, 2).save("no/such/dir/p.json")
    if os.geteuid() != 0:  # root reads any file
        locked = tmp_path / "locked.urdf"
        locked.write_text("<robot/>")
        locked.chmod(0)
        with pytest.raises(PermissionError):
            crawler.CrawlerEnv(str(locked))


# A stand-in gymnasium (Debian 12 has none): the parts crawler uses, recording register().
FAKE_GYMNASIUM = textwrap.dedent("""
    import dataclasses, importlib, sys, types
    import numpy as np

    gym = types.ModuleType("gymnasium")
    class Env:
        metadata = {"render_modes": []}
        spec = None
    class Box:
        def __init__(self, low, high, dtype):
            self.low, self.high, self.dtype = np.asarray(low), np.asarray(high), dtype
            self.shape = self.low.shape
        def seed(self, seed=None):
            self.rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence(seed)))
            return [seed]
        def sample(self):
            return self.rng.uniform(self.low, self.high, size=self.shape)
    @dataclasses.dataclass
    class EnvSpec:
        id: str
        entry_point: object = None
        reward_threshold: object = None
        nondeterministic: bool = False
        max_episode_steps: object = None
        order_enforce: bool = True
        disable_env_checker: bool = False
        kwargs: dict = dataclasses.field(default_factory=dict)
        additional_wrappers: tuple = ()
        vector_entry_point: object = None
    calls = []
    def register(**kw):
        calls.append(kw)
        gym.envs.registry[kw["id"]] = EnvSpec(**kw)
    gym.Env, gym.register, gym.calls = Env, register, calls
    gym.spaces = types.SimpleNamespace(Box=Box)
    gym.envs = types.SimpleNamespace(registry={}, registration=types.SimpleNamespace(EnvSpec=EnvSpec))
    gym.vector = types.SimpleNamespace(VectorEnv=type("VectorEnv", (), {}))
    sys.modules["gymnasium"] = gym

    import crawler
    assert crawler._gym is gym
    assert calls == [dict(id="Crawler-v0", entry_point="crawler:_gymnasium_env",
                          vector_entry_point="crawler:VectorEnv", max_episode_steps=20,
                          kwargs={"urdf": "robots/crawler.urdf"})], calls
    importlib.reload(crawler)  # registered once: gymnasium would warn of an override
    assert len(calls) == 1

    def load(entry_point):  # gymnasium's load_env_creator
        module, name = entry_point.split(":")
        return getattr(importlib.import_module(module), name)

    spec = gym.envs.registry["Crawler-v0"]
    # gymnasium.make: the entry point with the registered kwargs, TimeLimit(20) outside, so the
    # env's own limit is off; render modes from the creator's metadata
    maker = load(spec.entry_point)
    assert "rgb_array_list" in maker.metadata["render_modes"]
    env = maker(**spec.kwargs)
    assert isinstance(env, crawler.CrawlerEnv) and isinstance(env, Env)
    assert env.max_episode_steps is None
    assert isinstance(env.action_space, Box) and isinstance(env.spec, EnvSpec)
    env.reset(seed=1)
    a = env.action_space.sample()
    env.reset(seed=1)
    assert np.array_equal(env.action_space.sample(), a)
    # gymnasium.make_vec with the vector entry point: the registered limit as a keyword
    vec = load(spec.vector_entry_point)(num_envs=2, max_episode_steps=spec.max_episode_steps,
                                        **spec.kwargs)
    assert isinstance(vec, gym.vector.VectorEnv) and vec.max_episode_steps == 20
    assert isinstance(vec.single_action_space, Box) and vec.action_space.shape == (2, 2)
    obs, infos = vec.reset(seed=0)
    assert obs.shape == (2, 3) and infos == {}
    print("ok")
""")


def test_registration_with_a_stand_in_gymnasium():
    out = subprocess.run([sys.executable, "-c", FAKE_GYMNASIUM], capture_output=True, text=True,
                         timeout=120, env=dict(os.environ))
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.stdout.strip() == "ok"


def test_with_gymnasium_itself():
    gym = pytest.importorskip("gymnasium")
    env = gym.make("Crawler-v0")
    env.reset(seed=0)
    flags = [env.step(env.action_space.sample())[3] for _ in range(20)]
    assert flags == [False] * 19 + [True]
    vec = gym.make_vec("Crawler-v0", num_envs=2)
    assert isinstance(vec.unwrapped, crawler.VectorEnv) and vec.unwrapped.max_episode_steps == 20
