"""``rhtn sweep``: the grid from the command line, bad input, and resuming after SIGKILL."""

import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

from rhtn.cli import main
from rhtn.lab.store import RESULTS_FILE, ResultsStore

TINY = ["--world", "oreschu", "--agents", "adaptive,compliant", "--episodes", "3"]


def _count(directory):
    with ResultsStore.open(directory) as store:
        return store.count()


def test_sweep_runs_the_grid_then_a_rerun_runs_nothing(tmp_path, capsys):
    assert (
        main(["sweep", *TINY, "--p", "0,0.5", "--out", str(tmp_path), "--backend", "serial"]) == 0
    )
    assert "12 episodes" in capsys.readouterr().out
    assert main(["sweep", *TINY, "--p", "0:0.5:0.5", "--out", str(tmp_path)]) == 0
    out, err = capsys.readouterr()
    assert "0 run now, 12 already stored" in out
    assert err == ""  # no progress bar when stderr is not a terminal
    assert _count(tmp_path) == 12


def test_p_from_a_range_and_from_a_list_are_the_same_episodes(tmp_path, capsys):
    main(["sweep", *TINY, "--p", "0:0.3:0.15", "--out", str(tmp_path), "--backend", "serial"])
    main(["sweep", *TINY, "--p", "0.15,0.3", "--out", str(tmp_path), "--backend", "serial"])
    assert "0 run now, 12 already stored" in capsys.readouterr().out.splitlines()[-1]


def _one_line_error(capsys, *fragments):
    out, err = capsys.readouterr()
    assert out == ""
    assert err.count("\n") == 1, err
    for fragment in fragments:
        assert fragment in err


def test_bad_p_unknown_world_or_agent_exit_2_with_one_line(tmp_path, capsys):
    out = str(tmp_path / "r")
    assert main(["sweep", *TINY, "--p", "0:0.5", "--out", out]) == 2
    _one_line_error(capsys, "rhtn sweep: error: --p '0:0.5'")
    assert main(["sweep", "--world", "mars", "--out", out]) == 2
    _one_line_error(capsys, "unknown world 'mars'")
    assert main(["sweep", "--agents", "adaptive,hero", "--out", out]) == 2
    _one_line_error(capsys, "unknown agent 'hero'")
    assert main(["sweep", *TINY, "--workers", "0", "--out", out]) == 2
    _one_line_error(capsys, "--workers must be at least 1")


def test_a_corrupt_results_file_is_refused_and_kept(tmp_path, capsys):
    garbage = b"not a database, but somebody's notes\n" * 100
    (tmp_path / RESULTS_FILE).write_bytes(garbage)
    assert main(["sweep", *TINY, "--p", "0", "--out", str(tmp_path)]) == 2
    _one_line_error(capsys, str(tmp_path / RESULTS_FILE), "not an rhtn results file")
    assert (tmp_path / RESULTS_FILE).read_bytes() == garbage


def _children(pid):
    """The pids of ``pid``'s child processes (Linux /proc)."""
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as handle:
            text = handle.read()
    except OSError:
        return []
    return [int(c) for c in text.split()]


def _alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as handle:
            return handle.read().split(") ")[1][0] != "Z"
    except OSError:
        return False


@pytest.mark.parametrize("backend", ["serial", "process"])
def test_a_sweep_killed_mid_run_resumes_to_the_same_complete_results(tmp_path, backend):
    grid = ["--world", "oreschu", "--p", "0:0.5:0.05", "--episodes", "40"]
    command = [sys.executable, "-m", "rhtn", "sweep", *grid, "--chunk", "10"]
    run = [*command, "--backend", backend, "--workers", "2"]
    total = 3 * 11 * 40
    killed = tmp_path / "killed"
    child = subprocess.Popen([*run, "--out", str(killed)], stdout=subprocess.DEVNULL)
    workers = []
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:  # wait for the first committed batches
            if (killed / RESULTS_FILE).exists():
                try:
                    if _count(killed) >= 30:
                        break
                except Exception:  # the file is being created
                    pass
            time.sleep(0.01)
        workers = _children(child.pid)
        os.kill(child.pid, signal.SIGKILL)
    finally:
        child.wait()
    assert child.returncode == -signal.SIGKILL
    stored = _count(killed)  # opening runs SQLite's integrity check
    assert 30 <= stored < total, "the kill should land mid-run"
    assert stored % 10 == 0  # whole batches only
    if backend == "process" and sys.platform.startswith("linux"):
        assert len(workers) == 2
        deadline = time.monotonic() + 10
        while any(_alive(w) for w in workers) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not any(_alive(w) for w in workers), "pool workers outlived their sweep"

    subprocess.run([*run, "--out", str(killed)], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(
        [*command, "--backend", "serial", "--out", str(tmp_path / "clean")],
        check=True,
        stdout=subprocess.DEVNULL,
    )
    db = sqlite3.connect(killed / RESULTS_FILE)
    keys = db.execute("SELECT COUNT(DISTINCT world || agent || p || episode) FROM episodes")
    assert keys.fetchone()[0] == total
    assert db.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    db.close()
    with ResultsStore.open(killed) as a, ResultsStore.open(tmp_path / "clean") as b:
        assert a.rows() == b.rows()


def test_options_beyond_the_paper_get_their_own_configuration_hash(tmp_path, capsys):
    base = ["sweep", "--world", "oreschu", "--agents", "adaptive-plan,adaptive-wait",
            "--episodes", "2", "--p", "0,0.5", "--backend", "serial"]
    assert main([*base, "--out", str(tmp_path / "a")]) == 0
    assert main([*base, "--lookahead", "3", "--wind", "0.1", "--gap", "0",
                 "--out", str(tmp_path / "b")]) == 0
    capsys.readouterr()
    with ResultsStore.open(tmp_path / "a") as store:
        plain_hash, plain = store.world_configs()["oreschu"]
        agents = {r["agent"] for r in store.rows()}
    with ResultsStore.open(tmp_path / "b") as store:
        other_hash, other = store.world_configs()["oreschu"]
    assert agents == {"adaptive-plan", "adaptive-wait"}
    assert plain_hash != other_hash
    assert other["agent_options"] == {"lookahead": 3} and other["wind"] == 0.1
    assert other["zone_gap"] == 0 and "agent_options" not in plain
    # Mixing them into one results file is refused, naming what differs.
    assert main([*base, "--lookahead", "3", "--out", str(tmp_path / "a")]) == 2
    assert "differing settings: agent_options" in capsys.readouterr().err


def test_the_energy_directive_is_an_oreschu_option(tmp_path, capsys):
    assert main(["sweep", "--world", "all", "--energy-directive", "--out", str(tmp_path)]) == 2
    _one_line_error(capsys, "--energy-directive is an O-RESCHU option")
    assert main(["sweep", "--world", "oreschu", "--agents", "adaptive", "--episodes", "1",
                 "--p", "0", "--energy-directive", "--backend", "serial",
                 "--out", str(tmp_path)]) == 0
    with ResultsStore.open(tmp_path) as store:
        assert store.world_configs()["oreschu"][1]["energy_directive"] is True


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["sweep", "--seed", "-1"], "--seed must be 0 or more, got -1"),
        (["reproduce", "--seed", "-1"], "--seed must be 0 or more, got -1"),
        (["sweep", "--ray-address", "127.0.0.1:1"], "--ray-address is for the ray backend"),
        (["reproduce", "--ray-address", "auto"], "--ray-address is for the ray backend"),
        (["sweep", "--world", "monster", "--agents", "adaptive", "--p", "0", "--episodes",
          "1000000000"], "the sweep would hold 1,000,000,000 episodes"),
    ],
)
def test_nonsense_sweep_options_exit_2_and_write_nothing(tmp_path, capsys, argv, message):
    assert main([*argv, "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
    assert not (tmp_path / "out").exists()


def test_a_zero_byte_results_file_is_refused_by_report_and_becomes_a_store_for_sweep(
    tmp_path, capsys
):
    (tmp_path / "results.sqlite").write_bytes(b"")
    for command in ("report", "plot"):
        assert main([command, str(tmp_path)]) == 2
        assert "is an empty database with no results" in capsys.readouterr().err
    assert (tmp_path / "results.sqlite").read_bytes() == b""
    sweep = ["sweep", "--world", "oreschu", "--agents", "adaptive", "--p", "0", "--episodes",
             "1", "--backend", "serial", "--out", str(tmp_path)]
    assert main(sweep) == 0
    assert "1 run now" in capsys.readouterr().out

