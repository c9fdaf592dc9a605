"""crawler.train, Policy, policy.json round trips (the format of `crawler train`)."""
import json
import os
import re
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import crawler

URDF = "robots/crawler.urdf"
TMP = os.environ.get("CRAWLER_TEST_TMP", "/tmp/crawler-python-test")


@pytest.fixture(scope="module", autouse=True)
def tmpdir_():
    os.makedirs(TMP, exist_ok=True)


@pytest.mark.parametrize("method", crawler.METHODS)
def test_train_toy(method):
    # CEM's rounds are 40 x 5 x 20 = 4000 steps by default: 10 x 1 x 20 = 200 here
    small = {"population": 10, "episodes": 1} if method == "cem" else {}
    r = crawler.train(method, steps=3000, seed=1, toy=True, eval_every=1000, **small)
    assert r.method == method and r.seed == 1
    c = r.curve
    assert list(c["env_steps"][:1]) == [0]
    # the budget is a hard cap: the run ends at the last whole iteration that fits (the GAs' and
    # SGA's and CEM's fit 3000 exactly; a CMA-ES / xNES generation is 14 x 20 = 280 steps: 2800)
    expected = 2800 if method in ("cmaes", "xnes") else 3000
    assert c["env_steps"][-1] == expected and r.env_steps == expected
    assert len(c["eval_mean"]) == len(c["env_steps"]) >= 4
    assert np.all(np.isfinite(c["eval_mean"]))
    assert r.best_parameters.shape == (2 * (2 * 2 + 1),)
    np.testing.assert_array_equal(r.policy.parameters, r.best_parameters)
    # the curve is curve.csv's
    csv = r.curve_csv().splitlines()
    assert csv[0].startswith("env_steps,eval_mean") and len(csv) == 1 + len(c["env_steps"])


def test_method_settings_are_keyword_arguments():
    assert crawler.method_settings("sga")["sga_rate"] == 0.01
    assert crawler.method_settings("cmaes")["population"] == 14
    r = crawler.train("cmaes", steps=1200, seed=2, toy=True, eval_every=600, population=20)
    assert r.env_steps == 1200  # 3 generations of 20 x 20
    with pytest.raises(ValueError, match="sga_rate"):
        crawler.train("ga-is", steps=1000, toy=True, sga_rate=0.1)  # not a GA-IS setting
    with pytest.raises(ValueError, match="unknown method 'cma'"):
        crawler.method_settings("cma")


def test_train_learns_on_toy():
    r = crawler.train("ga-is", steps=20000, seed=0, toy=True, eval_every=5000)
    assert r.curve["eval_mean"][-1] > r.curve["eval_mean"][0] + 0.1


def test_train_deterministic():
    a = crawler.train("ga-is", steps=600, seed=7, urdf=URDF, eval_every=300, eval_episodes=2)
    b = crawler.train("ga-is", steps=600, seed=7, urdf=URDF, eval_every=300, eval_episodes=2)
    np.testing.assert_array_equal(a.best_parameters, b.best_parameters)
    np.testing.assert_array_equal(a.curve["eval_mean"], b.curve["eval_mean"])


def test_threads_change_nothing():
    a = crawler.train("naive-ga", steps=800, seed=3, urdf=URDF, eval_every=400, eval_episodes=4)
    b = crawler.train("naive-ga", steps=800, seed=3, urdf=URDF, eval_every=400, eval_episodes=4,
                      threads=2)
    np.testing.assert_array_equal(a.best_parameters, b.best_parameters)
    assert a.curve_csv() == b.curve_csv()
    with pytest.raises(ValueError, match="threads"):
        crawler.train("ga-is", steps=1000, toy=True, threads=0)


def test_same_as_crawler_train():
    # the Python learner is `crawler train`: same seed and settings, same policy.json parameters
    exe = os.environ.get("CRAWLER_EXE")
    if not exe:
        pytest.skip("CRAWLER_EXE (the crawler program) not set; ctest sets it")
    out = os.path.join(TMP, "cli-train")
    subprocess.run(["rm", "-rf", out], check=True)
    subprocess.run([exe, "train", "--urdf", URDF, "--steps", "600", "--seed", "5", "--eval-every",
                    "300", "--eval-episodes", "2", "--quiet", "--out", out], check=True)
    r = crawler.train("ga-is", steps=600, seed=5, urdf=URDF, eval_every=300, eval_episodes=2)
    path = os.path.join(TMP, "py-policy.json")
    r.save_policy(path)
    with open(os.path.join(out, "policy.json")) as f:
        cli = json.load(f)
    with open(path) as f:
        py = json.load(f)
    assert py == cli
    # and curve.csv
    with open(os.path.join(out, "curve.csv")) as f:
        assert f.read() == r.curve_csv()


def test_policy_save_load_round_trip():
    theta = np.linspace(-2, 2, 14)
    p = crawler.Policy(3, 2, theta)
    path = os.path.join(TMP, "policy.json")
    p.save(path, urdf=URDF)
    q = crawler.load_policy(path)
    np.testing.assert_array_equal(q.parameters, theta)  # exact: parameters_hex
    assert (q.observation_size, q.action_size, q.urdf) == (3, 2, URDF)
    x = np.array([0.2, 0.7, 1.0])
    np.testing.assert_array_equal(p.mean(x), q.mean(x))
    a = q.sample(x, seed=3)
    assert a.shape == (2,) and np.all((a >= 0) & (a <= 1))
    np.testing.assert_array_equal(a, q.sample(x, seed=3))


def test_load_shipped_policy():
    p = crawler.load_policy("assets/policies/crawler-ceiling.json")
    assert p.parameters.shape == (14,)
    env = crawler.CrawlerEnv(URDF)
    obs, _ = env.reset(seed=0)
    total = 0.0
    for _ in range(20):
        obs, r, *_ = env.step(p.mean(obs))
        total += r
    assert total / 20 > 3.0  # the class ceiling: 5.05 cm/step with its mean action


@pytest.mark.parametrize("call, words", [
    (lambda: crawler.train("cma", steps=10, toy=True), "cma"),
    (lambda: crawler.train("ga-is", steps=10), "urdf"),
    (lambda: crawler.train("ga-is", steps=10, toy=True, urdf=URDF), "exclude"),
    (lambda: crawler.train("ga-is", steps=10, toy=True, population=1), "population"),
    (lambda: crawler.Policy(3, 2, np.zeros(5)), "14"),
    (lambda: crawler.load_policy("README.md"), "README.md"),
    (lambda: crawler.Policy(3, 2).mean([1.0]), "size"),
])
def test_bad_input(call, words):
    with pytest.raises(ValueError) as e:
        call()
    assert words in str(e.value) and "\n" not in str(e.value)


def test_train_finds_its_urdf_as_the_program_does():
    # a missing URDF is the OSError of its errno, naming the file; a relative path that does not
    # exist from here is looked up in crawler.DATA_DIR, as `crawler train --urdf` does
    with pytest.raises(FileNotFoundError, match="train: urdf.*missing.urdf"):
        crawler.train("ga-is", steps=600, urdf="missing.urdf")
    here = os.getcwd()
    try:
        os.chdir(TMP)
        r = crawler.train("ga-is", steps=600, eval_every=600, eval_episodes=1,
                          urdf="robots/crawler.urdf")
    finally:
        os.chdir(here)
    assert r.env_steps == 600


def test_bad_policy_file():
    path = os.path.join(TMP, "edited.json")
    crawler.Policy(3, 2, np.ones(14)).save(path)
    with open(path) as f:
        j = json.load(f)
    j["parameters"][4] = 9.0  # edited without parameters_hex
    with open(path, "w") as f:
        json.dump(j, f)
    with pytest.raises(ValueError, match=r"'parameters' \[4\]"):
        crawler.load_policy(path)


def test_robot_options_load_the_robot_and_travel_in_policy_json():
    # touch_links adds a sensor without editing the URDF: S = 2 joints + tip + forearm
    env = crawler.CrawlerEnv(URDF, touch_links=["forearm"])
    assert env.observation_space.shape == (4,)
    with pytest.raises(ValueError, match="no_such_link"):
        crawler.CrawlerEnv(URDF, touch_links=["no_such_link"])
    with pytest.raises(ValueError, match="fixed_base"):
        crawler.CrawlerEnv(URDF, fixed_base="yes")
    r = crawler.train("ga-is", steps=600, seed=1, urdf=URDF, eval_every=600, eval_episodes=2,
                      touch_links=["forearm"], env_config={"physics_hz": 120.0})
    path = os.path.join(TMP, "py-touch-policy.json")
    r.save_policy(path)
    with open(path) as f:
        saved = json.load(f)
    assert saved["robot"]["touch_links"] == ["forearm"]
    assert saved["env_config"]["physics_hz"] == 120.0
    exe = os.environ.get("CRAWLER_EXE")
    if exe:  # `crawler eval` replays the robot and env the Python run was trained with
        out = subprocess.run([exe, "eval", "--policy", path, "--episodes", "1"], check=True,
                             capture_output=True, text=True).stdout
        assert ", T=2, 120 Hz," in out


BUDGET = "[1, 1099511627776]"  # learn::kMaxBudgetSteps: `crawler train --steps`
SEEDS = "[0, 18446744073709551615]"


@pytest.mark.parametrize("keywords, words", [
    (dict(steps=2**41), f"train: steps must be in {BUDGET}, not '2199023255552'"),
    (dict(steps=-1), f"train: steps must be in {BUDGET}, not '-1'"),
    (dict(steps=0), f"train: steps must be in {BUDGET}, not '0'"),
    # the project's rule: an integer has no fraction or exponent, so a float is refused
    (dict(steps=1e3), f"steps must be a whole number in {BUDGET} written without a fraction or "
                      "exponent, not '1000.0'"),
    (dict(steps=2.0), "not '2.0'"),
    (dict(steps=True), "train: steps must be a number, not a bool"),
    (dict(steps=np.bool_(True)), "steps must be a number, not a bool"),
    (dict(steps="3000"), "train: steps must be a number, not str"),
    (dict(steps=10**30), "steps does not fit in 64 bits"),
    (dict(eval_every=0), f"train: eval_every must be in {BUDGET}, not '0'"),
    (dict(eval_every=2**41), f"eval_every must be in {BUDGET}"),
    (dict(eval_episodes=0), "train: eval_episodes must be in [1, 100000], not '0'"),
    (dict(eval_episodes=2.5), "eval_episodes must be a whole number in [1, 100000]"),
    (dict(eval_steps=10**7), "train: eval_steps must be in [1, 1000000], not '10000000'"),
    (dict(threads=1025), "train: threads must be in [1, 1024], not '1025'"),
    (dict(threads=1.0), "threads must be a whole number in [1, 1024]"),
    (dict(seed=-1), f"train: seed must be in {SEEDS}, not '-1'"),
    (dict(seed=2**64), "seed does not fit in 64 bits"),
    (dict(seed=0.5), f"seed must be a whole number in {SEEDS}"),
    # a method setting: Python's int has no bound, the setting's range refuses it
    (dict(population=2**40), "train: population must be in [3, 100000], not '1099511627776'"),
])
def test_train_numbers_follow_the_flags_rule(keywords, words):
    # the ranges of `crawler train`'s flags, a ValueError naming the keyword (never pybind11's
    # TypeError with the private _train signature). The numbers are checked before anything
    # else; the bad population makes a number that slipped through fail at once instead of
    # training 2^41 steps.
    args = dict(steps=3000, toy=True, population=1)
    args.update(keywords)
    with pytest.raises(ValueError) as e:
        crawler.train("ga-is", **args)
    assert words in str(e.value) and "\n" not in str(e.value)


def test_numbers_at_the_ends_of_their_ranges_and_numpy_integers():
    r = crawler.train("sga", steps=np.int64(40), seed=2**64 - 1, toy=True, eval_every=40,
                      eval_episodes=1, eval_steps=1)
    assert r.seed == 2**64 - 1 and r.env_steps == 40
    p = crawler.Policy(3, 2)
    np.testing.assert_array_equal(p.sample([0.5] * 3, 2**64 - 1), p.sample([0.5] * 3, 2**64 - 1))


@pytest.mark.parametrize("call, words", [
    (lambda: crawler.CrawlerEnv(URDF, max_episode_steps=0),
     "CrawlerEnv: max_episode_steps must be in [1, 1000000], not '0'"),
    (lambda: crawler.CrawlerEnv(URDF, max_episode_steps=5.0),
     "max_episode_steps must be a whole number in [1, 1000000]"),
    (lambda: crawler.CrawlerEnv(URDF).reset(seed=-1),
     "CrawlerEnv.reset: seed must be in [0, 18446744073709551615], not '-1'"),
    (lambda: crawler.CrawlerEnv(URDF).reset(seed=1.5), "not '1.5'"),
    (lambda: crawler.CrawlerEnv(URDF).rollout(np.zeros((2, 2)), seed=-1),
     "CrawlerEnv.rollout: seed must be in"),
    (lambda: crawler.Policy(3, 2).sample([0.5] * 3, -1),
     "Policy.sample: seed must be in [0, 18446744073709551615], not '-1'"),
    (lambda: crawler.Policy(3, 2).sample([0.5] * 3, True), "seed must be a number, not a bool"),
    (lambda: crawler.CrawlerEnv(URDF, physics_hz=2**40),
     "CrawlerEnv: physics_hz must be in [30, 100000], not '1099511627776'"),
    (lambda: crawler.train("ga-is", steps=3000, urdf=URDF, env_config={"physics_hz": 2**40}),
     "CrawlerEnv: physics_hz must be in [30, 100000]"),
    # sizes: refused as the flags refuse them, not truncated by int() or a raw TypeError
    (lambda: crawler.Renderer(crawler.CrawlerEnv(URDF), width=64.7),
     "Renderer: width must be a whole number in [16, 8192]"),
    (lambda: crawler.Renderer(crawler.CrawlerEnv(URDF), samples=0),
     "Renderer: samples must be in [1, 16], not '0'"),
    (lambda: crawler.Policy(2.0, 2), "Policy: observation_size must be a whole number"),
    (lambda: crawler.Policy(3, 0), "Policy: action_size must be in [1, 100000], not '0'"),
])
def test_env_and_policy_numbers_follow_the_flags_rule(call, words):
    with pytest.raises(ValueError) as e:
        call()
    assert words in str(e.value) and "\n" not in str(e.value)


def exploding_urdf():
    # robots/crawler.urdf with 10 mg arms, tiny inertias and 1e4 efforts and velocities: the
    # physics blows up in every episode (tests/app/cli_robustness_test.cpp's explodingUrdf)
    with open(URDF) as f:
        u = f.read()
    u = re.sub(r'<mass value="0\.(10|08|02)"/>', '<mass value="1e-5"/>', u)
    u = re.sub(r'ixx="[^"]+" ixy="0" ixz="0" iyy="[^"]+" iyz="0" izz="[^"]+"',
               'ixx="1e-11" ixy="0" ixz="0" iyy="1e-11" iyz="0" izz="1e-11"', u)
    u = re.sub(r'effort="[0-9.]+"', 'effort="1e4"', u)
    u = re.sub(r'velocity="[0-9.]+"', 'velocity="1e4"', u)
    os.makedirs(TMP, exist_ok=True)  # other test files call this before test_learn's fixture
    path = os.path.join(TMP, "exploding.urdf")
    with open(path, "w") as f:
        f.write(u)
    return path


@pytest.mark.parametrize("threads", [1, 2])
def test_train_stops_with_physics_fault_when_most_episodes_fault(threads):
    # the rule of `crawler train` (learn/fault_rule.hpp): checked after every iteration, so the
    # run stops after the first generation (30 episodes), all faulted
    urdf = exploding_urdf()
    assert issubclass(crawler.PhysicsFault, RuntimeError)
    with pytest.raises(crawler.PhysicsFault) as e:
        crawler.train("ga-is", steps=3000, urdf=urdf, threads=threads)
    msg = str(e.value)
    assert msg.startswith(os.path.abspath(urdf) + ": the physics blew up in 30 of 30 training "
                          "episodes (last: "), msg
    assert "check the URDF's masses, inertias, limits and efforts" in msg and "\n" not in msg


def test_curve_has_the_columns_of_curve_csv():
    r = crawler.train("ga-is", steps=1200, seed=1, urdf=URDF, eval_every=600, eval_episodes=2)
    lines = r.curve_csv().splitlines()
    header = lines[0].split(",")
    assert list(r.curve) == header
    assert header[-5:] == ["episodes", "faulted_episodes", "eval_faulted", "fell_episodes",
                           "eval_fell"]
    rows = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    for k, name in enumerate(header):  # the same values, column by column
        np.testing.assert_array_equal(r.curve[name], rows[:, k])
    # at 0, 600 and 1200 env steps: the initial 30 episodes, then 2 per GA-IS generation of 40
    np.testing.assert_array_equal(r.curve["episodes"], [0, 30, 60])
    assert not np.any(r.curve["faulted_episodes"]) and not np.any(r.curve["eval_faulted"])
    assert not np.any(r.curve["fell_episodes"]) and not np.any(r.curve["eval_fell"])


LONG_TRAIN = """
import signal
import sys
import crawler
# Python's own handler, even when this test was started with SIGINT ignored (a background job)
signal.signal(signal.SIGINT, signal.default_int_handler)
try:
    print("started", flush=True)
    crawler.train("ga-is", steps=2**40, toy=True, eval_every=2**40, eval_episodes=1)
except KeyboardInterrupt:
    print("KeyboardInterrupt", flush=True)
    sys.exit(3)
"""


def test_ctrl_c_stops_train():
    # SIGINT reaches Python's handler between two iterations (the learner's stop hook), so a
    # long train ends with KeyboardInterrupt instead of running to the end of its budget
    p = subprocess.Popen([sys.executable, "-c", LONG_TRAIN], stdout=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "started"
        time.sleep(0.5)  # inside train, the GIL released
        assert p.poll() is None
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        p.wait(timeout=5)
        assert time.monotonic() - sent < 2.0
        assert p.returncode == 3 and p.stdout.read().strip() == "KeyboardInterrupt"
    finally:
        p.kill()
        p.wait()
        p.stdout.close()


def test_a_policy_class_is_a_choice_and_travels_with_the_policy(tmp_path):
    # issue 24: train(policy_class=...) as `crawler train --policy-class`; the class is part of
    # the policy (save/load), and a time-dependent class takes the decision index t
    r = crawler.train("ga-is", steps=1200, seed=3, toy=True, eval_every=600,
                      policy_class="periodic-gaussian")
    p = r.policy
    assert p.policy_class == "periodic-gaussian"
    assert len(p.parameters) == 13  # toy env: J = 2, T = 0: (6 + 0) 2 + 1
    x = np.array([0.5, 0.5])
    means = [p.mean(x, t=t) for t in range(4)]
    assert any(not np.allclose(means[0], m) for m in means[1:])  # it moves with t
    assert np.array_equal(p.sample(x, 7, t=2), p.sample(x, 7, t=2))
    path = tmp_path / "periodic.json"
    r.save_policy(str(path))
    q = crawler.load_policy(str(path))
    assert q.policy_class == "periodic-gaussian"
    assert np.array_equal(q.parameters, p.parameters)
    assert np.array_equal(q.mean(x, t=3), p.mean(x, t=3))
    # the paper's class ignores t
    g = crawler.Policy(2, 2, np.linspace(-1, 1, 10))
    assert np.array_equal(g.mean(x, t=0), g.mean(x, t=5))
    with pytest.raises(ValueError, match="unknown policy kind 'cpg'"):
        crawler.Policy(2, 2, policy_class="cpg")
    with pytest.raises(ValueError, match="t must be in"):
        p.mean(x, t=-1)
