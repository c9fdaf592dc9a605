"""crawler.CrawlerEnv: Gymnasium's reset/step shape, spaces, determinism, bad input."""
import math

import numpy as np
import pytest

import crawler

URDF = "robots/crawler.urdf"


@pytest.fixture(scope="module")
def env():
    return crawler.CrawlerEnv(URDF)


def test_spaces(env):
    # default crawler: 2 servos + 1 touch sensor
    assert env.observation_space.shape == (3,)
    assert env.action_space.shape == (2,)
    np.testing.assert_array_equal(env.action_space.low, [0, 0])
    np.testing.assert_array_equal(env.action_space.high, [1, 1])
    np.testing.assert_array_equal(env.observation_space.high, [1, 1, 1])
    assert env.action_space.low.dtype == np.float64


def test_reset_and_step_shape(env):
    obs, info = env.reset(seed=0)
    assert isinstance(info, dict)
    assert obs.shape == (3,) and obs.dtype == np.float64
    assert env.observation_space.contains(obs)
    out = env.step(env.action_space.high)
    assert len(out) == 5
    obs, reward, terminated, truncated, info = out
    assert obs.shape == (3,)
    assert isinstance(reward, float) and math.isfinite(reward)
    assert terminated is False and truncated is False
    assert info["end"] in ("reached", "touch", "timeout", "fault")
    assert info["substeps"] >= 1
    assert info["sim_seconds"] == pytest.approx(info["substeps"] / 240.0)
    assert info["sim_time"] == pytest.approx(info["sim_seconds"])


def test_same_actions_same_episode():
    actions = [[1, 0], [0, 1], [1, 1], [0, 0]] * 3
    runs = []
    for _ in range(2):
        e = crawler.CrawlerEnv(URDF)
        e.reset(seed=3)
        runs.append([e.step(a)[:2] for a in actions])
    for (o1, r1), (o2, r2) in zip(*runs):
        np.testing.assert_array_equal(o1, o2)
        assert r1 == r2


def test_gait_moves_forward():
    # assets/gaits/crawler.gait played as `crawler gait` plays it (a keyframe is repeated until
    # it is reached or the step times out) crawls forward: +124 cm in 40 steps (README, Robots)
    keyframes = [[0, 0], [1, 0], [1, 1], [0, 1]]
    e = crawler.CrawlerEnv(URDF, max_episode_steps=None)
    e.reset(seed=0)
    phase, total = 0, 0.0
    for _ in range(40):
        obs, r, _, _, info = e.step(keyframes[phase])
        total += r
        at = np.max(np.abs(obs[:2] - keyframes[phase])) <= 0.02
        if at or info["end"] in ("reached", "timeout"):
            phase = (phase + 1) % 4
    assert total > 60.0  # cm
    assert e.body_position[0] > 0.6


def test_rollout_matches_python_loop():
    e = crawler.CrawlerEnv(URDF)
    rng = np.random.default_rng(0)
    actions = rng.uniform(size=(30, 2))
    in_cpp = e.rollout(actions, seed=0)
    e.reset(seed=0)
    in_py = np.array([e.step(a)[1] for a in actions])
    np.testing.assert_array_equal(in_cpp, in_py)


def test_truncation():
    e = crawler.CrawlerEnv(URDF, max_episode_steps=3)
    e.reset(seed=0)
    flags = [e.step([0.5, 0.5])[3] for _ in range(3)]
    assert flags == [False, False, True]


def test_config_changes_the_env():
    slow = crawler.CrawlerEnv(URDF, physics_hz=120.0, reward="speed")
    assert "120" in slow.describe()
    assert slow.reward_unit == "cm/s"


def test_heading_and_action_range_are_keywords():
    # heading 180 earns the negative of heading 0's reward for the same actions, bit for bit
    # in the body's motion; action_range 0.5 halves how far action 1 moves each joint
    gait = [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]] * 3
    def rewards(**config):
        e = crawler.CrawlerEnv(URDF, max_episode_steps=None, **config)
        e.reset(seed=0)
        return np.array([e.step(a)[1] for a in gait])
    np.testing.assert_allclose(rewards(heading=180.0), -rewards(), rtol=0, atol=1e-9)
    assert rewards().sum() > 1.0
    def reach(**config):
        e = crawler.CrawlerEnv(URDF, step_timeout=5.0, **config)
        e.reset(seed=0)
        e.step([0.5, 1.0])
        return e.step([0.5, 1.0])[0][1]  # elbow position, normalised over its whole range
    full, half = reach(), reach(action_range=0.5)
    assert full > 0.9 and 0.3 < half < 0.8, (full, half)


def test_other_urdf():
    e = crawler.CrawlerEnv("robots/crawler_arm3.urdf")
    assert e.action_space.shape[0] == 3
    obs, _ = e.reset(seed=0)
    assert obs.shape == e.observation_space.shape
    e.step(e.action_space.low)


@pytest.mark.parametrize("make, exc, words", [
    (lambda: crawler.CrawlerEnv("no/such.urdf"), FileNotFoundError, "no/such.urdf"),
    (lambda: crawler.CrawlerEnv("robots"), IsADirectoryError, "folder"),
    (lambda: crawler.CrawlerEnv("README.md"), ValueError, "README.md"),
    (lambda: crawler.CrawlerEnv(URDF, physics_hz=-1.0), ValueError, "physics_hz"),
    (lambda: crawler.CrawlerEnv(URDF, bogus=1), TypeError, "bogus"),
    (lambda: crawler.CrawlerEnv(URDF, reward="fast"), ValueError, "reward"),
    (lambda: crawler.CrawlerEnv(URDF, render_mode="human"), ValueError, "render_mode"),
])
def test_bad_construction(make, exc, words):
    with pytest.raises(exc) as e:
        make()
    assert words in str(e.value)
    assert "\n" not in str(e.value)


def test_bad_steps():
    e = crawler.CrawlerEnv(URDF)
    with pytest.raises(ValueError, match="reset"):
        e.step([0.5, 0.5])
    e.reset(seed=0)
    for bad, words in [([0.5], "size"), ([0.5, float("nan")], "non-finite"),
                       ([0.5, 1.5], None),  # clipped (clip_actions=True), not refused
                       ("ab", "not an array of numbers"), ([[0.5, 0.5]], "1-D")]:
        if words is None:
            assert e.step(bad)[4]["clipped"] is True
            continue
        with pytest.raises(ValueError, match=words) as err:
            e.step(bad)
        assert "\n" not in str(err.value)


def test_gymnasium_check_env():
    gym = pytest.importorskip("gymnasium")
    from gymnasium.utils.env_checker import check_env
    e = crawler.CrawlerEnv(URDF, max_episode_steps=20)
    assert isinstance(e, gym.Env)
    check_env(e, skip_render_check=True)
