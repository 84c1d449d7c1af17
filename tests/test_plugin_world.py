"""examples/plugin-world: a third world and a variant, found through entry points alone.

The plugin is "installed" as pip installs a package: a ``.dist-info`` directory with the
``entry_points.txt`` its ``pyproject.toml`` declares, on the import path beside its
source. rhtn then finds WILDFIRE and ``adaptive-hold`` through
:func:`importlib.metadata.entry_points`, the code path of a ``pip install -e``, and every
command plays, stores, reports, draws, replays and explains the plugin's world with no
change in ``src/``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from rhtn.cli import main
from rhtn.worlds.registry import WORLDS
from rhtn.worlds.variants import VARIANTS

PLUGIN = Path(__file__).resolve().parent.parent / "examples" / "plugin-world"


def install(site: Path) -> None:
    """Write the plugin's distribution metadata into ``site``, as pip would."""
    project = tomllib.loads((PLUGIN / "pyproject.toml").read_text())["project"]
    info = site / f"rhtn_wildfire-{project['version']}.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(
        f"Metadata-Version: 2.1\nName: {project['name']}\nVersion: {project['version']}\n"
    )
    lines = []
    for group, points in project["entry-points"].items():
        lines += [f"[{group}]", *(f"{name} = {value}" for name, value in points.items()), ""]
    (info / "entry_points.txt").write_text("\n".join(lines))


@pytest.fixture
def plugin(tmp_path, monkeypatch):
    """The plugin installed for this test only: the registries find it, then forget it."""
    site = tmp_path / "site"
    install(site)
    monkeypatch.syspath_prepend(str(PLUGIN / "src"))
    monkeypatch.syspath_prepend(str(site))
    WORLDS.reload()
    VARIANTS.reload()
    yield site
    monkeypatch.undo()
    for name in [m for m in sys.modules if m.startswith("rhtn_wildfire")]:
        del sys.modules[name]
    WORLDS.reload()
    VARIANTS.reload()


def test_the_plugin_joins_both_registries_after_rhtns_own(plugin):
    assert list(WORLDS) == ["oreschu", "monster", "wildfire"]
    assert list(VARIANTS)[-1] == "adaptive-hold"
    assert WORLDS["wildfire"].label("lost") == "UAVs lost to the fire per episode (of 3)"
    assert WORLDS["wildfire"].name == "wildfire"  # its simulator's, from its configuration
    assert WORLDS["wildfire"].x_axis == "probability p that a burning cell spreads (per tick)"
    assert VARIANTS["adaptive-hold"].drawing.marker == "P"


def test_run_explain_replay_and_render_play_the_plugin_world(plugin, tmp_path, capsys):
    trace = tmp_path / "fire.jsonl"
    argv = ["run", "wildfire", "--agent", "adaptive-hold", "--p", "0.3", "--seed", "2"]
    assert main([*argv, "--json", "--trace", str(trace)]) == 0
    result = json.loads(capsys.readouterr().out)
    assert (result["domain"], result["agent"]) == ("wildfire", "adaptive-hold")
    assert {"goals", "discrepancies", "lost", "burning"} <= set(result)
    assert result["discrepancies"] == 0 and result["lost"] == 0
    assert main(["run", "wildfire", "--agent", "compliant", "--p", "0.3", "--seed", "2"]) == 0
    table = capsys.readouterr().out
    assert "lost" in table and "of 3" in table and "of 24" in table
    assert main(["explain", str(trace)]) == 0
    assert "it would fly into fire" in capsys.readouterr().out
    assert main(["replay", str(trace), "--out", str(tmp_path / "fire.html")]) == 0
    page = (tmp_path / "fire.html").read_text()
    assert '"title": "WILDFIRE"' in page
    assert main(["render", "wildfire", "--seed", "2", "--out", str(tmp_path / "f.png")]) == 0
    assert main(["render", "--from-trace", str(trace), "--gif", str(tmp_path / "f.gif")]) == 0
    assert (tmp_path / "f.png").stat().st_size > 0 and (tmp_path / "f.gif").stat().st_size > 0


def test_sweep_report_and_plot_store_and_show_the_plugins_own_measures(plugin, tmp_path, capsys):
    out = tmp_path / "fire"
    assert main(["sweep", "--world", "wildfire", "--agents", "compliant,adaptive,adaptive-hold",
                 "--p", "0,0.3", "--episodes", "3", "--out", str(out), "--backend",
                 "serial"]) == 0
    assert "18 episodes" in capsys.readouterr().out
    assert main(["report", str(out)]) == 0
    report = (out / "REPORT.md").read_text()
    assert "### WILDFIRE" in report and "UAVs lost to the fire per episode (of 3)" in report
    assert main(["plot", str(out)]) == 0
    assert sorted(p.name for p in (out / "figures").glob("wildfire_*.png")) == [
        "wildfire_burning.png", "wildfire_discrepancies.png", "wildfire_goals.png",
        "wildfire_lost.png"]
    from rhtn.lab.store import ResultsStore

    with ResultsStore.open(out) as store:
        rows = store.rows()
    assert len(rows) == 18 and all(isinstance(r["lost"], int) for r in rows)
    compliant = sum(r["lost"] for r in rows if r["agent"] == "compliant")
    careful = sum(r["lost"] for r in rows if r["agent"] != "compliant")
    assert careful == 0 < compliant


def test_the_gymnasium_env_and_the_shield_take_the_plugin_world(plugin):
    gymnasium = pytest.importorskip("gymnasium")
    from rhtn.envs import WORLD_ID, DirectiveShield

    env = gymnasium.make(WORLD_ID, world="wildfire", p=0.3)
    obs, info = env.reset(seed=2)
    assert obs.shape == (3, 4, 12, 12) and info["measures"]["burning"] == 3
    shielded = DirectiveShield(gymnasium.make(WORLD_ID, world="wildfire", p=0.3))
    shielded.reset(seed=2)
    shielded.action_space.seed(0)
    done = False
    while not done:
        _, _, terminated, truncated, info = shielded.step(shielded.action_space.sample())
        done = terminated or truncated
    assert info["measures"]["lost"] == 0 and info["measures"]["discrepancies"] == 0


def test_a_fresh_process_finds_the_plugin_on_its_path(plugin):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(plugin), str(PLUGIN / "src"), *sys.path])}
    proc = subprocess.run(
        [sys.executable, "-m", "rhtn", "run", "wildfire", "--seed", "1", "--json"],
        capture_output=True, text=True, env=env, check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["domain"] == "wildfire"


def test_a_broken_plugin_is_one_line_naming_its_entry_point(plugin, tmp_path):
    broken = tmp_path / "broken"
    info = broken / "rhtn_broken-0.1.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: rhtn-broken\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[rhtn.worlds]\nmars = rhtn_no_such_world:MARS\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(broken), *sys.path])}
    proc = subprocess.run([sys.executable, "-m", "rhtn", "run", "oreschu"], capture_output=True,
                          text=True, env=env, check=False)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert "entry point mars = rhtn_no_such_world:MARS (group rhtn.worlds of rhtn-broken)" \
        in proc.stderr


def test_the_extended_experiment_and_the_ablation_take_the_plugin_world(plugin, tmp_path):
    from rhtn.lab.ablation import run_ablation, write_ablation
    from rhtn.lab.extended import ARMS, extended_section, run_extended
    from rhtn.lab.grid import Grid

    def small(arm, seed):
        return Grid(("oreschu", "wildfire"), arm.agents, (0.0, 0.3), 2, seed)

    assert "adaptive-hold" in ARMS[0].agents  # the arms read the registry when asked
    run_extended(tmp_path / "ext", arms=ARMS, grid_of=small, backend="serial")
    text = "\n".join(extended_section(tmp_path / "ext"))
    assert "### WILDFIRE" in text and "| lookahead 3 | adaptive-hold |" in text
    wildfire = text.split("### WILDFIRE", 1)[1].split("###", 1)[0]
    assert "wind q = 0.1" not in wildfire  # it has no wind: it sits that arm out
    assert "| WILDFIRE | adaptive-plan: more goals than adaptive |" in text

    def grid(worlds, seed):
        return Grid(worlds, ("compliant", "adaptive"), (0.0,), 1, seed)

    run_ablation(tmp_path / "abl", worlds=("wildfire",), replicates=1, grid=grid,
                 backend="serial")
    report, *_ = write_ablation(tmp_path / "abl", 1, ("wildfire",), grid=grid)
    assert "## WILDFIRE: pooled means" in report.read_text()


def test_the_plugin_world_plays_the_same_episodes_on_one_simulator(plugin):
    # A sweep plays a cell's episodes on one simulator reset from each seed (run_episodes).
    from rhtn.worlds.episode import run_episode, run_episodes

    seeds = [3, 0, 3, 1]
    for agent in ("compliant", "adaptive", "adaptive-hold"):
        assert run_episodes("wildfire", agent, 0.3, seeds) == [
            run_episode("wildfire", agent, 0.3, seed) for seed in seeds]
