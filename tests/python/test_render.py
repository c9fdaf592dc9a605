"""Frames as numpy arrays, PNG and GIF writing."""
import os

import numpy as np
import pytest

import crawler

URDF = "robots/crawler.urdf"
TMP = os.environ.get("CRAWLER_TEST_TMP", "/tmp/crawler-python-test")


@pytest.fixture(scope="module", autouse=True)
def tmpdir_():
    os.makedirs(TMP, exist_ok=True)


def test_frame_array():
    env = crawler.CrawlerEnv(URDF, render_mode="rgb_array", render_width=96, render_height=64)
    env.reset(seed=0)
    f = env.render()
    assert f.shape == (64, 96, 3) and f.dtype == np.uint8
    assert f.base is not None and not f.flags["OWNDATA"]  # the renderer's image, not a copy
    assert f.flags["C_CONTIGUOUS"]
    assert f.std() > 10  # a picture, not a blank
    # the robot moves: the next frame differs
    for a in [[1, 1], [1, 0]]:
        env.step(a)
    assert np.any(env.render() != f)


def test_no_render_mode_returns_none():
    env = crawler.CrawlerEnv(URDF)
    env.reset(seed=0)
    assert env.render() is None


def test_renderer_and_png_round_trip():
    env = crawler.CrawlerEnv(URDF)
    env.reset(seed=0)
    r = crawler.Renderer(env, 80, 60, samples=1, follow=False)
    f = r.render()
    path = os.path.join(TMP, "frame.png")
    crawler.write_png(path, f)
    with open(path, "rb") as fh:
        assert fh.read(8) == b"\x89PNG\r\n\x1a\n"
    np.testing.assert_array_equal(crawler.read_png(path), f)


def test_gif():
    frames = [np.full((10, 12, 3), v, np.uint8) for v in (0, 128, 255)]
    path = os.path.join(TMP, "a.gif")
    crawler.write_gif(path, frames, fps=10)
    with open(path, "rb") as fh:
        data = fh.read()
    assert data[:6] == b"GIF89a" and b"NETSCAPE2.0" in data and data[-1:] == b";"


@pytest.mark.parametrize("frame, words", [
    (np.zeros((4, 4), np.uint8), "H x W x 3"),
    (np.zeros((4, 4, 3), np.float64), "uint8"),
    (np.zeros((4, 4, 4), np.uint8), "H x W x 3"),
    ("img", "numpy array"),
])
def test_bad_frames(frame, words):
    with pytest.raises(ValueError, match=words):
        crawler.write_png(os.path.join(TMP, "bad.png"), frame)


def test_bad_png_path():
    with pytest.raises(OSError, match="no/such/dir"):  # a file error (issue 25)
        crawler.write_png("no/such/dir/x.png", np.zeros((4, 4, 3), np.uint8))
