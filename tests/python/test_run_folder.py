"""crawler.train(out=, resume=, force=, progress=): the run as a folder (io::TrainingRun), the
same folder `crawler train --out` writes; a killed run resumes byte for byte; Ctrl-C saves."""
import os
import signal
import subprocess
import sys

import pytest

import crawler

FILES = ("checkpoint.bin", "curve.csv", "policy.json")
ARGS = dict(method="ga-is", steps=4000, seed=3, toy=True, eval_every=500, eval_episodes=2)


def read(folder):
    out = {}
    for f in FILES:
        with open(os.path.join(folder, f), "rb") as fh:
            out[f] = fh.read()
    return out


def child(code, folder):
    """Runs `code` in a child interpreter (ARGS and FOLDER defined); returns the process."""
    prelude = "import crawler, os, signal, sys\nARGS = %r\nFOLDER = %r\n" % (ARGS, folder)
    return subprocess.run([sys.executable, "-c", prelude + code], capture_output=True, text=True,
                          timeout=120)


def test_a_run_with_out_writes_the_folder_of_crawler_train(tmp_path):
    seen = []
    r = crawler.train(out=tmp_path / "run", progress=seen.append, **ARGS)
    assert r.out == str(tmp_path / "run")
    files = read(tmp_path / "run")
    assert files["policy.json"].startswith(b"{")
    assert files["curve.csv"].decode().count("\n") == 1 + len(r.curve["env_steps"])
    # progress saw every record, with its numbers
    assert [d["env_steps"] for d in seen] == list(r.curve["env_steps"])
    assert seen[-1]["budget"] == 4000 and seen[-1]["eval_mean"] == r.curve["eval_mean"][-1]
    assert os.path.exists(tmp_path / "run" / ".crawler-manifest")
    # the same run without a folder: the same learner, bit for bit
    assert crawler.train(**ARGS).curve_csv() == r.curve_csv()


def test_a_killed_run_resumes_byte_for_byte(tmp_path):
    whole = tmp_path / "whole"
    crawler.train(out=whole, **ARGS)
    # killed outright (SIGKILL: nothing runs after it) at its third record: every file is the
    # one saved at that record
    killed = child("""
n = [0]
def kill(record):
    n[0] += 1
    if n[0] == 3:
        os.kill(os.getpid(), signal.SIGKILL)
crawler.train(out=FOLDER, progress=kill, **ARGS)
""", str(tmp_path / "killed"))
    assert killed.returncode == -signal.SIGKILL, killed.stderr
    assert read(tmp_path / "killed") != read(whole)
    with pytest.raises(ValueError, match=r"resume=True to continue that run.*force=True"):
        crawler.train(out=tmp_path / "killed", **ARGS)
    r = crawler.train(out=tmp_path / "killed", resume=True, **ARGS)
    assert r.env_steps == 4000
    assert read(tmp_path / "killed") == read(whole)


def test_ctrl_c_saves_the_run_and_raises_keyboard_interrupt(tmp_path):
    folder = str(tmp_path / "stopped")
    p = child("""
signal.signal(signal.SIGINT, signal.default_int_handler)
n = [0]
def ctrl_c(record):
    n[0] += 1
    if n[0] == 2:
        os.kill(os.getpid(), signal.SIGINT)
try:
    crawler.train(out=FOLDER, progress=ctrl_c, **ARGS)
except KeyboardInterrupt:
    sys.exit(3)
""", folder)
    assert p.returncode == 3, p.stderr
    r = crawler.train(out=folder, resume=True, steps=4000, seed=3, toy=True, eval_every=500,
                      eval_episodes=2)
    assert r.env_steps == 4000


def test_an_exception_from_progress_stops_the_run_saved(tmp_path):
    class Enough(Exception):
        pass

    def stop(record):
        if record["env_steps"] >= 1000:
            raise Enough()

    with pytest.raises(Enough):
        crawler.train(out=tmp_path / "run", progress=stop, **ARGS)
    curve = (tmp_path / "run" / "curve.csv").read_text().splitlines()
    assert curve[-1].startswith("1000,"), curve[-1]


def test_resume_names_the_differences_with_the_keywords(tmp_path):
    crawler.train(out=tmp_path / "run", **dict(ARGS, steps=1000))
    with pytest.raises(ValueError, match=r"seed 3 in the checkpoint, 4 now.*arguments of the "
                                         r"original run"):
        crawler.train(out=tmp_path / "run", resume=True, **dict(ARGS, seed=4))
    with pytest.raises(ValueError, match=r"population 30 in the checkpoint, 40 now"):
        crawler.train(out=tmp_path / "run", resume=True, population=40, **ARGS)
    with pytest.raises(ValueError, match=r"steps 500 is less than the 1000 env steps"):
        crawler.train(out=tmp_path / "run", resume=True, **dict(ARGS, steps=500))
    with pytest.raises(ValueError, match=r"resume=True needs out="):
        crawler.train(resume=True, **ARGS)
    with pytest.raises(ValueError, match=r"nothing to resume"):
        crawler.train(out=tmp_path / "empty", resume=True, **ARGS)
    # force=True replaces the run; a folder of the user's own is refused, even with force=True
    crawler.train(out=tmp_path / "run", force=True, **dict(ARGS, steps=600))
    assert (tmp_path / "run" / "curve.csv").read_text().splitlines()[-1].startswith("600,")
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "thesis.txt").write_text("keep")
    with pytest.raises(ValueError, match=r"holds no crawler output"):
        crawler.train(out=mine, force=True, **ARGS)
    assert (mine / "thesis.txt").read_text() == "keep"


def test_crawler_train_resumes_a_python_run(tmp_path):
    exe = os.environ.get("CRAWLER_EXE")
    if not exe:
        pytest.skip("CRAWLER_EXE not set (ctest sets it)")
    crawler.train(out=tmp_path / "run", **dict(ARGS, steps=1000))
    crawler.train(out=tmp_path / "whole", **ARGS)
    p = subprocess.run([exe, "train", "--toy", "--steps", "4000", "--seed", "3", "--eval-every",
                        "500", "--eval-episodes", "2", "--out", str(tmp_path / "run"), "--resume",
                        "--quiet"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    for f in FILES:
        assert read(tmp_path / "run")[f] == read(tmp_path / "whole")[f], f


def test_rollout_is_one_episode_of_the_episode_loop():
    # CrawlerEnv.rollout runs env::runEpisode: a fault ends the episode there (it used to reset
    # and go on) and, as every faulted episode, is worth 0
    import numpy as np
    from test_learn import exploding_urdf
    e = crawler.CrawlerEnv(exploding_urdf())
    actions = np.tile([[0.0, 1.0], [1.0, 0.0]], (20, 1))
    rewards = e.rollout(actions, seed=0)
    assert 1 <= len(rewards) < len(actions)
    assert not np.any(rewards)
    with pytest.raises(ValueError, match="reset"):
        e.step([0.5, 0.5])  # the episode ended in a fault
    ok = crawler.CrawlerEnv("robots/crawler.urdf")
    assert len(ok.rollout(actions, seed=0)) == len(actions)
