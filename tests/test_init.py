"""`lincoulomb init`: every template documents every key and passes its command as written."""

import re

import pytest

from lincoulomb.cli import main
from lincoulomb.design import KINDS as REGISTRY

#: Where each kind's loader declares its keys (the template must mention every one).
KEYS = {
    "tether": ("lincoulomb.tether.designfile",
               ("TOP_KEYS", "FORMATION_KEYS", "CONTROL_KEYS", "SIMULATION_KEYS", "REQUIREMENT_KEYS"),
               ("lincoulomb.robust.designfile", "KEYS")),
    "invariant": ("lincoulomb.invariant.designfile", ("TOP_KEYS", "CONTROL_KEYS", "HOLD_KEYS"),
                  ("lincoulomb.invariant.designfile", "_HOLD_LIMITS")),
    "held": ("lincoulomb.invariant.designfile", ("TOP_KEYS", "CONTROL_KEYS", "HOLD_KEYS"),
             ("lincoulomb.invariant.designfile", "_HOLD_LIMITS")),
    "trio": ("lincoulomb.trio.designfile", ("TOP_KEYS", "TRIO_KEYS", "CONTROL_KEYS", "HOLD_KEYS"),
             ("lincoulomb.trio.designfile", "_LIMITS")),
    "barycenter": ("lincoulomb.barycenter.designfile", ("TOP_KEYS", "CHIEF_KEYS", "STUDY_KEYS", "MOMENTUM_KEYS"),
                   None),
}
#: Kinds whose template takes long to prove (the trio's 20-orbit proof: 25 s).
SLOW = ("trio", "held")


def test_every_kind_of_the_registry_has_its_keys_listed_here():
    assert sorted(KEYS) == sorted(k.name for k in REGISTRY)


@pytest.mark.parametrize("kind", [pytest.param(k, marks=[pytest.mark.slow] if k.name in SLOW else [], id=k.name)
                                  for k in REGISTRY])
def test_template_passes_its_command_as_written(kind, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    name = kind.name
    assert main(["init", name, f"my-{name}"]) == 0
    assert main([kind.command, f"my-{name}.toml"]) == 0
    if kind.command != "check" and name != "trio":    # `lincoulomb trio` is the trio check itself (20 s): not twice
        assert main(["check", f"my-{name}.toml"]) == 0


@pytest.mark.parametrize("kind", [k.name for k in REGISTRY])
def test_template_mentions_every_key_of_its_kind(kind):
    import importlib

    module_name, tables, extra = KEYS[kind]
    module = importlib.import_module(module_name)
    keys = {key for table in tables for key in getattr(module, table)}
    if extra is not None:
        more = getattr(importlib.import_module(extra[0]), extra[1])
        keys |= set(more.values() if isinstance(more, dict) else more)     # a mapping: field -> design-file key
    text = next(k for k in REGISTRY if k.name == kind).template
    missing = [k for k in keys if not re.search(rf"(^|[#\s\[]){re.escape(k)}\b", text, re.M)]
    assert not missing


def test_init_never_overwrites_and_checks_the_name(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "mine.toml").write_text("precious")
    assert main(["init", "tether", "x", "--out", "mine.toml"]) == 2
    assert (tmp_path / "mine.toml").read_text() == "precious"
    assert main(["init", "tether", "a/b"]) == 2
    err = capsys.readouterr().err
    assert "never overwrites" in err and "name: must be a plain file name" in err
