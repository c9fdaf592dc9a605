"""One CrawlerEnv or Renderer used from several Python threads: its calls release the GIL, so
they are serialised by the object's mutex (issue 23, finding 4); before, two threads in one
env's rollout() aborted the interpreter (double free, "pure virtual method called").

The threads run in a child interpreter, so that a crash fails the test instead of ending pytest.
"""
import os
import subprocess
import sys
import textwrap

HAMMER = textwrap.dedent("""
    import threading
    import numpy as np
    import crawler

    env = crawler.CrawlerEnv("robots/crawler.urdf")
    actions = np.random.default_rng(0).uniform(size=(15, 2))
    expected = env.rollout(actions, seed=0)          # sequential, before any thread
    results, errors = [], []

    def rollouts():
        try:
            for _ in range(6):
                results.append(env.rollout(actions, seed=0))
        except Exception as e:  # pragma: no cover - reported below
            errors.append(repr(e))

    def steps():  # step/reset and the state properties beside the rollouts
        try:
            for _ in range(6):
                env.reset(seed=0)
                for a in actions[:5]:
                    env.step(a)
                env.body_position, env.sim_time, env.joint_positions
        except Exception as e:  # pragma: no cover
            errors.append(repr(e))

    threads = [threading.Thread(target=f) for f in (rollouts, rollouts, steps)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    assert len(results) == 12
    for r in results:  # every rollout ran alone: the sequential rewards bit for bit
        np.testing.assert_array_equal(r, expected)

    # one renderer drawing one env from two threads: every frame the sequential one
    env.reset(seed=0)
    env.step([1.0, 0.0])
    renderer = crawler.Renderer(env, 48, 32, samples=1, follow=False)
    frame = renderer.render()
    frames = []

    def render():
        for _ in range(8):
            frames.append(renderer.render())

    threads = [threading.Thread(target=render) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(frames) == 16
    for f in frames:
        np.testing.assert_array_equal(f, frame)
    print("ok")
""")


def test_one_env_and_one_renderer_from_two_threads():
    out = subprocess.run([sys.executable, "-c", HAMMER], capture_output=True, text=True,
                         timeout=120, env=dict(os.environ))
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip() == "ok"
