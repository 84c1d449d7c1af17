"""What each install gives: the core without matplotlib, the extras, the Makefile and CI.

The installs themselves are not run here (they need the network); what is pinned is the
package metadata, the commands ``make`` would run, and the one-line message a missing
extra gives.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from rhtn.cli import main
from rhtn.extras import EXTRAS, MissingExtraError, require

ROOT = Path(__file__).resolve().parent.parent
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def names(requirements: list[str]) -> set[str]:
    """The distribution names of requirement strings (``"ray>=2.9"`` -> ``"ray"``)."""
    return {r.split("[")[0].split(">")[0].split("=")[0].split("<")[0].strip().lower()
            for r in requirements}


def test_the_core_install_has_no_matplotlib_and_no_optional_part():
    core = names(PROJECT["dependencies"])
    assert "matplotlib" not in core
    assert not core & {"ray", "gymnasium", "pettingzoo", "selenium", "mypy", "ruff", "pytest"}


def test_the_extras_are_plot_envs_ray_test_and_dev():
    extras = PROJECT["optional-dependencies"]
    assert set(extras) == {"plot", "envs", "ray", "test", "dev"}
    for extra, modules in EXTRAS.items():
        assert names(extras[extra]) == set(modules), extra
    assert "ray" not in names(extras["test"]) and "rhtn" in names(extras["test"])
    assert {"selenium", "pytest"} <= names(extras["test"])
    assert {"ruff", "mypy"} <= names(extras["dev"])
    assert not {"ruff", "mypy"} & names(extras["test"])


def test_a_missing_extra_is_named_in_one_line(monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    with pytest.raises(MissingExtraError, match=r"^rhtn plot needs matplotlib: "
                                                r"pip install 'rhtn\[plot\]'$"):
        require("plot", "rhtn plot")


@pytest.mark.parametrize("argv", [["plot", "DIR"], ["reproduce", "--out", "DIR"]])
def test_plot_and_reproduce_say_which_extra_to_install(argv, tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    out = tmp_path / "results"
    argv = [str(out) if a == "DIR" else a for a in argv]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install 'rhtn[plot]'" in err
    assert not out.exists()  # reproduce checks before it runs a single episode


def test_a_ray_sweep_without_ray_says_which_extra_to_install(monkeypatch):
    from rhtn.lab.executors import run_chunks

    monkeypatch.setitem(sys.modules, "ray", None)
    with pytest.raises(MissingExtraError, match=r"pip install 'rhtn\[ray\]'"):
        run_chunks([], lambda rows: None, episode_fn=None, config_hashes={}, backend="ray")


def make_dry_run(target: str, *extra: str) -> str:
    """The commands ``make -n target`` would run, in a copy without a venv."""
    if shutil.which("make") is None:
        pytest.skip("make is not installed")
    # Under `make test TEST_EXTRAS=test,ray` (as .ci/run runs it) the outer make hands its
    # command-line variables down through MAKEFLAGS: drop them, so the Makefile's own
    # defaults are what this reads.
    env = {k: v for k, v in os.environ.items()
           if k not in {"MAKEFLAGS", "MFLAGS", "MAKELEVEL", "MAKEOVERRIDES"}
           and not k.endswith("_EXTRAS")}
    return subprocess.run(
        ["make", "-n", "-C", str(ROOT), target, "VENV=/nonexistent/venv", *extra],
        capture_output=True, text=True, check=True, env=env,
    ).stdout


def test_make_reproduce_installs_only_the_plot_extra():
    commands = make_dry_run("reproduce")
    assert re.findall(r"-e '\.\[([^\]]*)\]'", commands) == ["plot"]
    assert "rhtn reproduce --out results" in commands


def test_make_test_installs_the_test_extra_and_ci_adds_ray():
    assert "install --quiet -e '.[test]'" in make_dry_run("test")
    assert "install --quiet -e '.[test,ray]'" in make_dry_run("test", "TEST_EXTRAS=test,ray")
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert ci[-1] == "make test TEST_EXTRAS=test,ray"
