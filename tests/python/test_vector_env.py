"""crawler.VectorEnv (issue 25 item 2): Gymnasium's vector API and autoreset, its envs stepped
in C++ threads, bit for bit n single CrawlerEnvs."""
import pickle
import sys
import threading
import time

import numpy as np
import pytest

import crawler

URDF = "robots/crawler.urdf"


def reference_run(n, seed, actions, mode, **kw):
    """n CrawlerEnvs driven as Gymnasium's SyncVectorEnv drives its envs (1.x next_step, 0.29
    same_step): the (obs, rewards, terminated, truncated) a VectorEnv must give."""
    envs = [crawler.CrawlerEnv(URDF, **kw) for _ in range(n)]
    obs = np.array([e.reset(seed=seed + i)[0] for i, e in enumerate(envs)])
    out, pending = [obs], [False] * n
    for a in actions:
        rows = []
        for i, e in enumerate(envs):
            if mode == "next_step" and pending[i]:
                rows.append((e.reset()[0], 0.0, False, False))
                pending[i] = False
                continue
            o, r, te, tr, _ = e.step(a[i])
            if mode == "same_step" and (te or tr):
                o = e.reset()[0]
            pending[i] = mode == "next_step" and (te or tr)
            rows.append((o, r, te, tr))
        out.append(tuple(np.array(c) for c in zip(*rows)))
    return out


@pytest.mark.parametrize("mode", ["next_step", "same_step"])
def test_bit_for_bit_n_single_envs(mode):
    n, steps = 3, 9
    rng = np.random.default_rng(1)
    actions = rng.uniform(-0.2, 1.2, size=(steps, n, 2))  # some outside the box: clipped
    expected = reference_run(n, 5, actions, mode, max_episode_steps=3)
    for threads in (1, 2):
        vec = crawler.VectorEnv(n, URDF, max_episode_steps=3, threads=threads,
                                autoreset_mode=mode)
        obs, infos = vec.reset(seed=5)
        np.testing.assert_array_equal(obs, expected[0])
        assert infos == {}
        for a, (o, r, te, tr) in zip(actions, expected[1:]):
            got = vec.step(a)
            for x, y in zip(got[:4], (o, r, te, tr)):
                np.testing.assert_array_equal(x, y)
        assert vec.threads == threads


def test_api_spaces_and_infos():
    vec = crawler.VectorEnv(2, URDF, max_episode_steps=2)
    assert vec.num_envs == 2 and vec.unwrapped is vec
    assert vec.single_observation_space.shape == (3,) and vec.single_action_space.shape == (2,)
    assert vec.observation_space.shape == (2, 3) and vec.action_space.shape == (2, 2)
    assert vec.metadata["autoreset_mode"] in ("next_step", getattr(
        getattr(crawler._gym, "vector", None), "AutoresetMode", {"x": 0}).__class__)
    obs, _ = vec.reset(seed=0)
    assert obs.shape == (2, 3) and obs.dtype == np.float64
    o, r, te, tr, infos = vec.step([[1.5, 0.0], [0.5, 0.5]])
    assert r.shape == te.shape == tr.shape == (2,)
    assert r.dtype == np.float64 and te.dtype == tr.dtype == np.bool_
    assert list(infos["clipped"]) == [True, False] and infos["_clipped"].all()
    assert set(infos["end"]) <= {"reached", "touch", "timeout"} and infos["substeps"].dtype == np.int64
    o, r, te, tr, infos = vec.step(vec.action_space.sample())
    assert tr.all()  # M = 2
    o, r, te, tr, infos = vec.step(vec.action_space.sample())  # next_step: the autoreset
    np.testing.assert_array_equal(o, obs)
    assert not r.any() and not te.any() and not tr.any() and infos == {}


def test_same_step_reports_the_final_observation():
    vec = crawler.VectorEnv(2, URDF, max_episode_steps=1, autoreset_mode="same_step")
    first, _ = vec.reset(seed=0)
    o, r, te, tr, infos = vec.step([[1, 0], [0, 1]])
    assert tr.all()
    np.testing.assert_array_equal(o, first)  # reset in the same step
    assert infos["_final_observation"].all() and infos["final_info"][1]["end"]
    single = crawler.CrawlerEnv(URDF)
    single.reset(seed=1)
    np.testing.assert_array_equal(infos["final_observation"][1], single.step([0, 1])[0])


def test_seeded_reset_seeds_the_spaces():
    a, b = crawler.VectorEnv(2, URDF), crawler.VectorEnv(2, URDF)
    a.reset(seed=7)
    b.reset(seed=7)
    np.testing.assert_array_equal(a.action_space.sample(), b.action_space.sample())
    np.testing.assert_array_equal(a.single_action_space.sample(), b.single_action_space.sample())
    assert a.np_random.random() == b.np_random.random()


@pytest.mark.parametrize("mode", ["next_step", "same_step"])
def test_async_gives_each_env_what_step_gives_it(mode):
    """send/recv with batch_size 1 on 2 threads: envs come back in any order, but env i's rows
    (its reset, then one per action sent) are those of step() with the same actions, bit for bit."""
    n, steps = 3, 9
    actions = np.random.default_rng(2).uniform(-0.2, 1.2, size=(steps, n, 2))
    lock = crawler.VectorEnv(n, URDF, max_episode_steps=3, threads=1, autoreset_mode=mode)
    first = lock.reset(seed=5)[0]
    expected = [lock.step(a) for a in actions]
    vec = crawler.VectorEnv(n, URDF, max_episode_steps=3, threads=2, autoreset_mode=mode,
                            batch_size=1)
    assert vec.batch_size == 1 and vec.spec.kwargs["batch_size"] == 1
    vec.async_reset(seed=5)
    done = [0] * n  # per env: its rows received after the reset row
    seen_reset = [False] * n
    while min(done) < steps or not all(seen_reset):
        obs, rew, te, tr, infos = vec.recv()
        assert obs.shape == (1, first.shape[1]) and rew.shape == (1,)
        i = int(infos["env_id"][0])
        if not seen_reset[i]:
            seen_reset[i] = True
            np.testing.assert_array_equal(obs[0], first[i])
            assert rew[0] == 0.0 and "end" not in infos
        else:
            k = done[i]
            done[i] += 1
            for got, want in zip((obs[0], rew[0], te[0], tr[0]), expected[k][:4]):
                np.testing.assert_array_equal(got, want[i])
            if mode == "same_step" and expected[k][4].get("_final_observation", [False] * n)[i]:
                np.testing.assert_array_equal(infos["final_observation"][0],
                                              expected[k][4]["final_observation"][i])
        if done[i] < steps:
            vec.send(actions[done[i], i], i)


def test_async_batches_and_refusals():
    v = crawler.VectorEnv(2, URDF, threads=2)  # batch_size: num_envs
    with pytest.raises(ValueError, match="call async_reset"):
        v.send([[0.5, 0.5]], [0])
    assert v.async_reset(seed=0) is None
    with pytest.raises(ValueError, match="env 0 has a result not yet received"):
        v.send([[0.5, 0.5]], [0])
    with pytest.raises(ValueError, match="do not mix"):
        v.step([[0.5, 0.5], [0.5, 0.5]])
    with pytest.raises(ValueError, match="do not mix"):
        v.reset(seed=0)
    o, r, te, tr, infos = v.recv()
    assert sorted(infos["env_id"].tolist()) == [0, 1] and o.shape == (2, 3)
    with pytest.raises(ValueError, match="0 results outstanding, fewer than batch_size = 2"):
        v.recv()
    with pytest.raises(ValueError, match="env_id must be in"):
        v.send([[0.5, 0.5]], [2])
    with pytest.raises(ValueError, match="env 1 twice"):
        v.send([[0.5, 0.5], [0.5, 0.5]], [1, 1])
    with pytest.raises(ValueError, match=r"actions must be \(len\(env_ids\), J\) = \(1, 2\)"):
        v.send([[0.5, 0.5], [0.5, 0.5]], [1])
    v.send([[1.0, 0.0], [0.0, 1.0]])  # every env
    o, r, te, tr, infos = v.recv()
    assert infos["_end"].all() and sorted(infos["env_id"].tolist()) == [0, 1]
    v.reset(seed=0)  # back to lockstep once nothing is outstanding
    assert v.step([[0.5, 0.5], [0.5, 0.5]])[1].shape == (2,)


def test_pickles_as_a_fresh_vector_env():
    vec = crawler.VectorEnv(2, URDF, max_episode_steps=4, threads=1)
    other = pickle.loads(pickle.dumps(vec))
    assert other.num_envs == 2 and other.max_episode_steps == 4 and other.spec == vec.spec
    np.testing.assert_array_equal(other.reset(seed=0)[0], vec.reset(seed=0)[0])


@pytest.mark.parametrize("call, words", [
    (lambda v: v.step([[0.5, 0.5]]), r"actions must be \(num_envs, J\) = \(2, 2\), not \(1, 2\)"),
    (lambda v: v.step("ab"), "not an array of numbers"),
    (lambda v: v.step([[0.5, np.nan], [0.5, 0.5]]), "env 0: non-finite"),
    (lambda v: v.reset(seed=[1]), "1 seeds for 2 envs"),
    (lambda v: v.reset(seed=-1), "VectorEnv.reset: seed must be in"),
    (lambda v: v.reset(seed=2**64 - 1), "seed \\+ num_envs - 1 must fit in 64 bits"),
])
def test_bad_steps_and_resets(call, words):
    v = crawler.VectorEnv(2, URDF)
    v.reset(seed=0)
    with pytest.raises(ValueError, match=words):
        call(v)


@pytest.mark.parametrize("kw, exc, words", [
    (dict(num_envs=0), ValueError, "VectorEnv: num_envs must be in [1, 4096], not '0'"),
    (dict(threads=0), ValueError, "VectorEnv: threads must be in [1, 1024], not '0'"),
    (dict(autoreset_mode="disabled"), ValueError, "autoreset_mode must be 'next_step' or 'same_step'"),
    (dict(max_episode_steps=2.0), ValueError, "max_episode_steps must be a whole number"),
    (dict(urdf="no/such.urdf"), FileNotFoundError, "VectorEnv: urdf"),
    (dict(bogus=1), TypeError, "bogus"),
])
def test_bad_construction(kw, exc, words):
    args = dict(num_envs=2, urdf=URDF)
    args.update(kw)
    with pytest.raises(exc) as e:
        crawler.VectorEnv(**args)
    assert words in str(e.value)


def test_refused_out_of_box_action_steps_no_env():
    v = crawler.VectorEnv(2, URDF, clip_actions=False)
    v.reset(seed=0)
    with pytest.raises(ValueError, match="env 1: action component 0 = 2 is outside"):
        v.step([[0.5, 0.5], [2.0, 0.5]])
    with pytest.raises(ValueError, match="call reset"):
        crawler.VectorEnv(1, URDF).step([[0.5, 0.5]])
    ref = crawler.VectorEnv(2, URDF)
    ref.reset(seed=0)
    for x, y in zip(v.step([[1, 0], [0, 1]])[:4], ref.step([[1, 0], [0, 1]])[:4]):
        np.testing.assert_array_equal(x, y)  # nothing was stepped by the refused call


def test_steps_release_the_gil():
    # A Python thread runs while step() simulates (steps that run to their 0.5 s timeout at
    # 20 kHz: 10,000 substeps each, on this thread: threads=1). With a switch interval of 30 s,
    # the interpreter never takes the GIL from a thread that holds it: the other thread runs
    # only when the GIL is given up, as step() does for its physics and time.sleep(0) does.
    vec = crawler.VectorEnv(1, URDF, physics_hz=20000.0, step_timeout=0.5, threads=1,
                            touch_debounce=100000, target_tolerance=1e-6)
    vec.reset(seed=0)
    count, started, stop = [0], threading.Event(), threading.Event()

    def spin():
        started.set()
        while not stop.is_set():
            count[0] += 1
            time.sleep(0)  # gives the GIL back: the main thread never waits for it

    interval = sys.getswitchinterval()
    t = threading.Thread(target=spin)
    t.start()
    started.wait()
    sys.setswitchinterval(30.0)
    try:
        ran = []
        for a in ([[1, 1]], [[0, 0]], [[1, 0]]):
            before = count[0]
            vec._v.step(a)  # the C++ call alone
            ran.append(count[0] - before)
    finally:
        sys.setswitchinterval(interval)
        stop.set()
        t.join()
    assert min(ran) > 0, ran


def table_policy(actions):
    """policy(obs, env_id) giving env i its own next row of `actions` (steps, n, J), in order."""
    calls = [0] * actions.shape[1]

    def policy(obs, i):
        assert obs.shape == (3,)
        k = calls[i]
        calls[i] += 1
        return actions[k, i]
    return policy, calls


@pytest.mark.parametrize("mode", ["next_step", "same_step"])
def test_collect_gives_each_env_what_step_gives_it(mode):
    # 3 envs on 2 workers (env 0 and 2 on one), episodes of 3: autoreset inside the collection
    n, steps = 3, 8
    actions = np.random.default_rng(2).uniform(-0.2, 1.2, size=(steps + 2, n, 2))
    expected = reference_run(n, 7, actions, mode, max_episode_steps=3)
    vec = crawler.VectorEnv(n, URDF, max_episode_steps=3, threads=2, autoreset_mode=mode)
    vec.reset(seed=7)
    policy, calls = table_policy(actions)
    obs, acts, rewards, terminated, truncated, infos = vec.collect(policy, steps)
    assert calls == [steps] * n
    assert obs.shape == (steps + 1, n, 3) and acts.shape == (steps, n, 2)
    np.testing.assert_array_equal(acts, actions[:steps])
    np.testing.assert_array_equal(obs[0], expected[0])
    for t in range(steps):
        o, r, te, tr = expected[t + 1]
        np.testing.assert_array_equal(obs[t + 1], o)
        np.testing.assert_array_equal(rewards[t], r)
        np.testing.assert_array_equal(terminated[t], te)
        np.testing.assert_array_equal(truncated[t], tr)
    assert truncated.sum() == 2 * n  # steps 3 and 6 (next_step: 3 and 7) end an episode
    assert infos["substeps"].shape == (steps, n) and len(infos["fault"]) == steps
    assert infos["clipped"].any()  # some actions were outside the box
    if mode == "next_step":
        assert not infos["stepped"][3].any()  # the autoreset calls
    # the envs go on from where the collection left them
    for a, (o, r, te, tr) in zip(actions[steps:], expected[steps + 1:]):
        got = vec.step(a)
        for x, y in zip(got[:4], (o, r, te, tr)):
            np.testing.assert_array_equal(x, y)


def test_collect_refusals_and_errors():
    v = crawler.VectorEnv(2, URDF, threads=2, clip_actions=False)
    half = lambda obs, i: np.full(2, 0.5)
    with pytest.raises(ValueError, match="call reset"):
        v.collect(half, 1)
    v.reset(seed=0)
    with pytest.raises(TypeError, match="policy must be callable"):
        v.collect(3, 1)
    with pytest.raises(ValueError, match="steps must be in"):
        v.collect(half, 0)
    with pytest.raises(ValueError, match=r"env 1, step 0: the policy's action must have shape \(2,\)"):
        v.collect(lambda obs, i: np.zeros(2 + i), 2)
    with pytest.raises(ValueError, match="env 0, step 2: action component 1 = 3 is outside"):
        v.collect(lambda obs, i, c=[0, 0]: (c.__setitem__(i, c[i] + 1),
                                            [0.5, 3.0 if i == 0 and c[i] > 2 else 0.5])[1], 4)  # env 0 only

    def fails(obs, i):
        raise RuntimeError("the user's policy failed")
    with pytest.raises(RuntimeError, match="the user's policy failed"):
        v.collect(fails, 3)
    with pytest.raises(ValueError, match="VectorEnv.step: collect\\(\\) is running"):
        v.collect(lambda obs, i: v.step([[0.5, 0.5], [0.5, 0.5]]), 1)  # would wait forever
    v.async_reset(seed=0)
    with pytest.raises(ValueError, match="do not mix"):
        v.collect(half, 1)
    v.recv()
    assert v.collect(half, 2)[2].shape == (2, 2)  # usable after every error


def test_collect_stops_on_ctrl_c():
    import _thread
    v = crawler.VectorEnv(2, URDF, threads=2)
    v.reset(seed=0)
    calls = [0]

    def policy(obs, i):
        calls[0] += 1
        if calls[0] == 10:
            _thread.interrupt_main()  # as Ctrl-C does: the main thread's signal flag
        return np.full(2, 0.5)
    with pytest.raises(KeyboardInterrupt):
        v.collect(policy, 100000)
    # stopped at the next check (every 0.1 s: some thousands of these short steps), long
    # before the 200,000 calls asked for
    assert calls[0] < 100000
    assert v.collect(lambda obs, i: np.full(2, 0.5), 1)[2].shape == (1, 2)


def test_readme_collect_example_runs():
    import os
    import re
    with open(os.path.join(os.getcwd(), "README.md")) as f:
        blocks = [b for b in re.findall(r"```py\n(.*?)```", f.read(), re.S) if ".collect(" in b]
    assert len(blocks) == 1
    scope = {"crawler": crawler, "np": np}
    exec(compile(blocks[0], "README.md", "exec"), scope)
    assert scope["rewards"].shape == (1000, 2) and scope["obs"].shape == (1001, 2, 3)
