"""The README's Python example (its ```python block) runs as written, from a folder that has
the repository's robots/ (it writes policy.json and frame.png there)."""
import os
import re

import numpy as np

ROOT = os.getcwd()  # ctest runs pytest from the repository root
TMP = os.environ.get("CRAWLER_TEST_TMP", "/tmp/crawler-python-test")


def test_readme_example():
    with open(os.path.join(ROOT, "README.md")) as f:
        blocks = re.findall(r"```python\n(.*?)```", f.read(), re.S)
    assert len(blocks) == 1
    code = blocks[0]
    assert len(code.strip().splitlines()) <= 11  # "a 10-line example" (+ its import)
    work = os.path.join(TMP, "readme")
    os.makedirs(work, exist_ok=True)
    if not os.path.exists(os.path.join(work, "robots")):
        os.symlink(os.path.join(ROOT, "robots"), os.path.join(work, "robots"))
    old = os.getcwd()
    os.chdir(work)
    try:
        scope = {}
        exec(compile(code, "README.md", "exec"), scope)
    finally:
        os.chdir(old)
    assert scope["frame"].shape == (480, 640, 3) and scope["frame"].dtype == np.uint8
    assert os.path.getsize(os.path.join(work, "frame.png")) > 1000
    assert os.path.exists(os.path.join(work, "policy.json"))
    assert scope["result"].env_steps >= 3000
