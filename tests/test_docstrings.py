"""The examples in the docstrings (Table 1, Table 2, Eq. 7, ...) run and hold."""

import doctest
import importlib
import pkgutil

import pytest

import lincoulomb

MODULES = sorted(m.name for m in pkgutil.walk_packages(lincoulomb.__path__, "lincoulomb.")
                 if not m.name.endswith("__main__"))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name))
    assert result.failed == 0


def test_the_examples_exist():
    attempted = sum(doctest.testmod(importlib.import_module(name)).attempted for name in MODULES)
    assert attempted >= 20
