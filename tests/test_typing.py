"""The package type-checks clean with mypy (the public API carries type hints; `py.typed` ships them)."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_mypy_finds_no_issue(tmp_path):
    from mypy import api

    stdout, stderr, status = api.run(["--config-file", str(ROOT / "pyproject.toml"), "--cache-dir", str(tmp_path),
                                      str(ROOT / "lincoulomb")])
    assert status == 0, stdout + stderr


def test_the_package_ships_its_type_marker():
    assert (ROOT / "lincoulomb" / "py.typed").is_file()
