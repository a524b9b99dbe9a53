"""The example of docs/python.md runs as it stands: its code block is written out as the user
would save it and run under pytest in a fresh process."""

import os
import re
import subprocess
import sys

from phong_test_support import SOURCE_DIR

MARKER = "<!-- example: test_my_shader.py -->"


def example_code():
    with open(os.path.join(SOURCE_DIR, "docs", "python.md"), encoding="utf-8") as f:
        page = f.read()
    assert page.count(MARKER) == 1
    block = re.match(r"\s*```python\n(.*?)\n```", page[page.index(MARKER) + len(MARKER):], re.S)
    assert block, "no python block after the marker"
    return block.group(1) + "\n"


def test_the_docs_example_passes(tmp_path):
    (tmp_path / "test_my_shader.py").write_text(example_code())
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "test_my_shader.py"],
                         cwd=tmp_path, capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "1 passed" in run.stdout


def test_the_docs_example_catches_a_wrong_shader(tmp_path):
    """The same test with a shader that forgets the ambient term's colour fails."""
    wrong = example_code().replace('np.array(scene["ambient"]) * m["ka"] * o', 'np.array(scene["ambient"]) * m["ka"]')
    assert wrong != example_code()
    (tmp_path / "test_my_shader.py").write_text(wrong)
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "test_my_shader.py"],
                         cwd=tmp_path, capture_output=True, text=True)
    assert run.returncode == 1 and "worst pixel" in run.stdout, run.stdout
