"""Sweeps sharing one results file: real processes on a real SQLite file split the work,
create the file without racing, and take over the claims of a process that died."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

from rhtn.lab.grid import EpisodeSpec, Grid, world_seed
from rhtn.lab.store import RESULTS_FILE, ClaimOwner, ResultsStore, episode_row
from rhtn.lab.sweep import run_sweep

WORKER = Path(__file__).with_name("sweep_worker.py")


def _env():
    src = Path(__file__).resolve().parents[2] / "src"
    return {**os.environ, "PYTHONPATH": f"{src}{os.pathsep}{os.environ.get('PYTHONPATH', '')}"}


def _start(out, episodes, delay, go=None):
    argv = [sys.executable, str(WORKER), str(out), str(episodes), str(delay)]
    if go is not None:
        argv.append(str(go))
    return subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=_env())


def _finish(proc):
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 0, err
    return int(out.split()[-1])


def _rows(out):
    with ResultsStore.open(out) as store:
        return store.rows()


def test_three_sweeps_started_at_once_create_one_file_and_split_the_work(tmp_path):
    go = tmp_path / "go"
    workers = [_start(tmp_path / "out", 24, 0.1, go) for _ in range(3)]
    deadline = time.monotonic() + 60
    while len(list(tmp_path.glob("ready-*"))) < 3:  # all three imported, at the start line
        assert time.monotonic() < deadline, "the sweeps never got ready"
        time.sleep(0.05)
    go.touch()
    ran = [_finish(w) for w in workers]
    rows = _rows(tmp_path / "out")
    assert sorted(r["episode"] for r in rows) == list(range(24))
    assert sum(ran) == 24  # no episode ran twice
    assert sum(n > 0 for n in ran) >= 2  # and the work was shared
    with sqlite3.connect(tmp_path / "out" / RESULTS_FILE) as db:
        assert db.execute("SELECT COUNT(*) FROM claims").fetchone()[0] == 0


def test_a_sweep_takes_over_the_chunk_of_a_sweep_that_was_killed(tmp_path):
    out = tmp_path / "out"
    stuck = _start(out, 4, 600)  # claims its first chunk, then sleeps in it
    db_path = out / RESULTS_FILE
    deadline = time.monotonic() + 60
    while True:
        assert time.monotonic() < deadline, "the first sweep never claimed a chunk"
        try:
            with sqlite3.connect(db_path) as db:
                if db.execute("SELECT COUNT(*) FROM claims").fetchone()[0]:
                    break
        except sqlite3.Error:
            pass  # not created yet
        time.sleep(0.05)
    stuck.send_signal(signal.SIGKILL)
    stuck.wait()
    grid = Grid(("oreschu",), ("adaptive",), (0.0,), 4, base_seed=5)
    result = run_sweep(grid, out, backend="serial", chunk=1, episode_fn=_quick_episode)
    assert (result.ran, result.already_stored) == (4, 0)
    assert len(_rows(out)) == 4


def _quick_episode(world, agent, p, seed, **config):
    return {"ticks": 1, "goals": 0, "penalty": 0, "discrepancies": 0}


def test_a_chunk_held_by_a_live_sweep_is_left_to_it(tmp_path):
    out = tmp_path / "out"
    grid = Grid(("oreschu",), ("adaptive",), (0.0,), 3, base_seed=5)
    run_sweep(grid, out, backend="serial", chunk=1, episode_fn=_quick_episode)  # create
    with ResultsStore.open(out, create=True) as store:
        other = ClaimOwner.this_process()  # alive: this very process
        wider = Grid(("oreschu",), ("adaptive",), (0.0,), 4, base_seed=5)
        config_hash = store.world_configs()["oreschu"][0]
        assert store.claim("oreschu", config_hash, "adaptive", "0", 3, 4, other) == set()
        assert store.claim("oreschu", config_hash, "adaptive", "0", 3, 4,
                           ClaimOwner.this_process()) is None

        def finish_it():
            time.sleep(0.3)
            spec = EpisodeSpec("oreschu", "adaptive", "0", 3, world_seed(5, "oreschu", 3))
            row = episode_row(spec, _quick_episode("oreschu", "adaptive", 0.0, spec.seed),
                              config_hash)
            with ResultsStore.open(out) as mine:
                mine.write([row], release=other)

        import threading

        thread = threading.Thread(target=finish_it)
        thread.start()
        result = run_sweep(wider, out, backend="serial", chunk=1, episode_fn=_quick_episode)
        thread.join()
    assert (result.ran, result.already_stored, result.by_others) == (0, 3, 1)
