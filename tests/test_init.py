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
    "tractor": ("lincoulomb.tractor.designfile", ("TOP_KEYS", "TRACTOR_KEYS", "SIMULATION_KEYS"),
                ("lincoulomb.tractor.designfile", "_LIMITS")),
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


@pytest.mark.parametrize("kind", [k.name for k in REGISTRY])
def test_a_name_with_quotes_is_written_as_a_toml_string_and_loads(kind, tmp_path, monkeypatch, capsys):
    from lincoulomb.design import read_design

    monkeypatch.chdir(tmp_path)
    name = 'a"b \'c\' {x}'
    assert main(["init", kind, name, "--out", "q.toml"]) == 0
    assert capsys.readouterr().out == f"wrote q.toml: {next(k for k in REGISTRY if k.name == kind).article} " \
        f"{next(k for k in REGISTRY if k.name == kind).noun} design; edit it, then run " \
        f"`lincoulomb {next(k for k in REGISTRY if k.name == kind).command} q.toml`\n"
    loaded = read_design(tmp_path / "q.toml", kind)
    assert loaded.design.name == name


def test_an_out_path_with_a_newline_stays_in_the_comments(tmp_path, monkeypatch, capsys):
    import tomllib

    monkeypatch.chdir(tmp_path)
    target = 'evil\nname = "hijack".toml'
    assert main(["init", "tether", "x", "--out", target]) == 0
    out = capsys.readouterr().out
    assert out.count("\n") == 1 and "evil\\nname" in out
    text = (tmp_path / target).read_text()
    assert tomllib.loads(text)["name"] == "x" and 'name = "hijack"' not in text.split("\n# ")[0]
    assert sum(line.startswith("name") for line in text.splitlines()) == 1


def test_an_out_in_a_missing_folder_is_bad_input_and_writes_nothing(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["init", "tether", "x", "--out", "nodir/x.toml"]) == 2
    assert capsys.readouterr().err == "lincoulomb init: error: --out: nodir/x.toml is in a folder that does not exist\n"
    assert list(tmp_path.iterdir()) == []


def test_a_template_that_does_not_load_is_never_written(tmp_path, monkeypatch, capsys):
    """The template is loaded before it is written: a broken one is an internal error and leaves nothing."""
    import dataclasses

    import lincoulomb.cli.init as init

    broken = {k.name: dataclasses.replace(k, template=k.template.replace("[formation]", "[formaton]"))
              for k in REGISTRY}
    monkeypatch.setattr(init, "_kinds", lambda: broken)
    monkeypatch.chdir(tmp_path)
    assert main(["init", "tether", "x"]) == 3
    assert "formaton" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []


def test_without_out_a_message_names_the_default_file_not_the_flag(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "x.toml").write_text("precious")
    assert main(["init", "tether", "x"]) == 2
    assert capsys.readouterr().err == ("lincoulomb init: error: output file: x.toml exists; lincoulomb init never "
                                       "overwrites a file; it is the default (no --out given): choose another with "
                                       "--out FILE\n")
    assert main(["init", "tether", "x", "--out", "x.toml"]) == 2
    assert capsys.readouterr().err == "lincoulomb init: error: --out: x.toml exists; lincoulomb init never overwrites a file\n"
    assert (tmp_path / "x.toml").read_text() == "precious"
    assert main(["init", "tether", "y"]) == 0
    assert capsys.readouterr().out == "wrote y.toml: a two-craft tether design; edit it, then run `lincoulomb check y.toml`\n"
