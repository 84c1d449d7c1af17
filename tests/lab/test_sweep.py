"""Sweeps of the real worlds: resuming, widening, refusing, and identical rows on every backend."""

import pytest

from rhtn.lab.grid import Grid
from rhtn.lab.store import ResultsFileError, ResultsStore
from rhtn.lab.sweep import run_sweep


def _grid(ps=(0.0, 0.5), episodes=3, agents=("compliant", "adaptive")):
    return Grid(("oreschu",), agents, ps, episodes, base_seed=11)


def _rows(directory):
    with ResultsStore.open(directory) as store:
        return store.rows()


def test_a_sweep_stores_every_episode_with_its_seed_and_measures(tmp_path):
    result = run_sweep(_grid(), tmp_path, backend="serial")
    assert (result.total, result.ran, result.already_stored) == (12, 12, 0)
    rows = _rows(tmp_path)
    assert len(rows) == 12
    assert {r["p"] for r in rows} == {"0", "0.5"}
    seeds = {(r["episode"], r["seed"]) for r in rows}
    assert len(seeds) == 3  # one world seed per episode index, for both agents and p
    assert all(r["goals"] is not None and r["penalty"] is not None for r in rows)
    assert all(r["gold"] is None and r["deaths"] is None for r in rows)


def test_a_rerun_skips_stored_episodes_and_a_wider_grid_adds_only_the_missing(tmp_path):
    run_sweep(_grid(), tmp_path, backend="serial")
    before = _rows(tmp_path)
    again = run_sweep(_grid(), tmp_path, backend="serial")
    assert (again.ran, again.already_stored) == (0, 12)
    wider = run_sweep(
        _grid(ps=(0.0, 0.25, 0.5), episodes=4, agents=("compliant", "nonadaptive", "adaptive")),
        tmp_path,
        backend="serial",
    )
    assert (wider.total, wider.already_stored, wider.ran) == (36, 12, 24)
    after = {(r["agent"], r["p"], r["episode"]): r for r in _rows(tmp_path)}
    assert len(after) == 36
    assert all(after[(r["agent"], r["p"], r["episode"])] == r for r in before)


def test_a_sweep_under_another_world_configuration_is_refused_and_writes_nothing(tmp_path):
    run_sweep(_grid(), tmp_path, backend="serial")
    before = _rows(tmp_path)
    with pytest.raises(ResultsFileError, match="another oreschu configuration.*energy"):
        run_sweep(_grid(), tmp_path, backend="serial", overrides={"oreschu": {"energy": 50}})
    with ResultsStore.open(tmp_path) as store:
        assert len(store.world_configs()) == 1
    assert _rows(tmp_path) == before


def test_a_sweep_under_another_base_seed_is_refused(tmp_path):
    run_sweep(_grid(), tmp_path, backend="serial")
    other = Grid(("oreschu",), ("adaptive",), (0.0,), 3, base_seed=12)
    with pytest.raises(ResultsFileError, match="base seed 11, not 12"):
        run_sweep(other, tmp_path, backend="serial")


def test_serial_process_and_ray_sweeps_store_identical_rows(tmp_path):
    pytest.importorskip("ray")
    grid = _grid(ps=(0.0, 0.3), episodes=4)
    run_sweep(grid, tmp_path / "serial", backend="serial")
    run_sweep(grid, tmp_path / "process", backend="process", workers=2, chunk=3)
    run_sweep(grid, tmp_path / "ray", backend="ray", workers=2, chunk=3)
    serial = _rows(tmp_path / "serial")
    assert len(serial) == 16
    assert _rows(tmp_path / "process") == serial
    assert _rows(tmp_path / "ray") == serial


class _Stop(Exception):
    pass


def _stop_at_once(world, agent, p, seed, **config):
    raise _Stop


def test_a_sweep_of_millions_of_episodes_holds_only_its_chunks_in_memory(tmp_path):
    import tracemalloc

    grid = Grid(("oreschu",), ("adaptive",), (0.0,), 3_000_000)
    tracemalloc.start()
    try:
        with pytest.raises(_Stop):
            run_sweep(grid, tmp_path, backend="serial", episode_fn=_stop_at_once)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    # The grid as a list of EpisodeSpec would take hundreds of MB; one chunk is tiny.
    assert peak < 5_000_000
    import sqlite3

    with sqlite3.connect(tmp_path / "results.sqlite") as db:  # the failed chunk's claim
        assert db.execute("SELECT COUNT(*) FROM episodes").fetchone()[0] == 0  # was released
        assert db.execute("SELECT COUNT(*) FROM claims").fetchone()[0] == 0


def test_the_specs_of_a_grid_are_produced_lazily():
    specs = Grid(("oreschu",), ("adaptive",), (0.0,), 9_000_000).specs()
    assert next(specs).episode == 0 and next(specs).episode == 1
