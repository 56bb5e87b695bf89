"""The README's Python API block is real usage: it runs, and it type-checks with ``mypy --strict``."""

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _block():
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Python API"):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_the_readme_api_block_runs(tmp_path):
    script = tmp_path / "readme_api.py"
    script.write_text(_block())
    done = subprocess.run([sys.executable, str(script)], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    (ROOT / "response.png").unlink()            # the block saves one figure in the current folder


def test_the_readme_api_block_type_checks_strictly(tmp_path, strict_mypy_cache):
    from mypy import api

    script = tmp_path / "readme_api.py"
    script.write_text(_block())
    stdout, stderr, status = api.run(["--strict", "--follow-imports=silent", "--cache-dir", str(strict_mypy_cache),
                                      str(script)])
    assert status == 0, stdout + stderr
