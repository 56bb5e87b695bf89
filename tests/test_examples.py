"""Every example runs, and says what it should."""

import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(script, *args, cwd):
    return subprocess.run([sys.executable, str(ROOT / "examples" / script), *args], cwd=cwd, capture_output=True,
                          text=True, timeout=600)


def test_gain_comparison_example(tmp_path):
    out = run("gain_comparison.py", "--orbits", "2", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert "C1=10, C2=1" in out.stdout and "fastest passing candidate: C1=12, C2=4" in out.stdout


def test_ci_gate_example(tmp_path):
    folder = tmp_path / "designs"
    folder.mkdir()
    for name in ("natarajan2006.toml", "natarajan2006-optimum.toml"):
        (folder / name).write_text((ROOT / "designs" / name).read_text())
    junit = tmp_path / "results.xml"
    out = run("ci_gate.py", str(folder), "--junit", str(junit), cwd=tmp_path)
    assert out.returncode == 1                     # the paper's 19.6 deg phase margin breaks the project's rule
    assert "natarajan2006; project rule: phase margin 19.6 deg < 20" in out.stdout
    assert "natarajan2006" in out.stdout and ET.parse(junit).getroot().tag == "testsuites"


def test_my_formation_study_example(tmp_path):
    out = run("my_formation_study.py", "--out", "study", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert "Routh-Hurwitz stable; slowest decay 1.000 Omega; requirements pass" in out.stdout
    assert (tmp_path / "study" / "response.png").read_bytes()[:4] == b"\x89PNG"
