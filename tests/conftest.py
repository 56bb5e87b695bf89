import os

# one BLAS thread: the three-craft designs solve hundreds of small DAREs, and on the shared 2-core machine a
# threaded BLAS makes each of them ~30x slower (72 ms against 2.6 ms for one 6-state dlqr)
for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import tempfile
from pathlib import Path

import pytest

# the suite's compiled functions go to a cache of its own, never to the user's (lincoulomb.core.cache)
os.environ.setdefault("LINCOULOMB_CACHE_DIR", tempfile.mkdtemp(prefix="lincoulomb-test-cache-"))

ROOT = Path(__file__).resolve().parents[1]
DESIGNS = ROOT / "designs"


@pytest.fixture(scope="session")
def strict_mypy_cache(tmp_path_factory):
    """One mypy cache for the ``--strict --follow-imports=silent`` runs: lincoulomb and its libraries are read once."""
    return tmp_path_factory.mktemp("mypy-strict")


@pytest.fixture
def paper_design():
    from lincoulomb import load_tether_design
    return load_tether_design(DESIGNS / "natarajan2006.toml")


@pytest.fixture
def write_design(tmp_path):
    """Write a TOML design file from text and return its path."""
    def write(text, name="design.toml"):
        path = tmp_path / name
        path.write_text(text)
        return path
    return write
