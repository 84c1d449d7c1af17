"""The SQLite results store: rows, resuming, and refusing foreign or mismatched files."""

import sqlite3

import pytest

from rhtn.lab.grid import EpisodeSpec
from rhtn.lab.store import RESULTS_FILE, ResultsFileError, ResultsStore, episode_row

CONFIG = {"grid": 20, "zones": 10}


def _row(agent="adaptive", p="0.15", episode=0, goals=4, config_hash="h1"):
    spec = EpisodeSpec("oreschu", agent, p, episode, seed=1000 + episode)
    result = {"domain": "oreschu", "agent": agent, "p": float(p), "seed": 1000 + episode,
              "ticks": 30, "goals": goals, "discrepancies": 0, "penalty": 70}  # fmt: skip
    return episode_row(spec, result, config_hash)


def _store_with_rows(tmp_path, rows):
    store = ResultsStore.open(tmp_path, create=True)
    store.bind_base_seed(0)
    store.bind_world("oreschu", "h1", CONFIG)
    store.write(rows)
    return store


def test_rows_read_back_as_written_with_every_measure(tmp_path):
    with _store_with_rows(tmp_path, [_row(episode=0), _row(episode=1, goals=5)]):
        pass
    with ResultsStore.open(tmp_path) as store:
        rows = store.rows()
    assert [(r["episode"], r["goals"], r["seed"], r["ticks"]) for r in rows] == [
        (0, 4, 1000, 30),
        (1, 5, 1001, 30),
    ]
    assert rows[0]["p"] == "0.15"
    assert rows[0]["penalty"] == 70
    assert rows[0]["gold"] is None  # an O-RESCHU episode has no gold
    assert rows[0]["config_hash"] == "h1"


def test_a_stored_episode_is_not_stored_twice(tmp_path):
    with _store_with_rows(tmp_path, [_row(episode=0)]) as store:
        assert store.write([_row(episode=0), _row(episode=1)]) == 1
        assert store.count() == 2
        assert store.stored_keys("oreschu", "h1") == {
            ("oreschu", "adaptive", "0.15", 0),
            ("oreschu", "adaptive", "0.15", 1),
        }
        assert store.stored_keys("oreschu", "other") == set()


def test_a_failing_batch_is_rolled_back_whole(tmp_path):
    bad = _row(episode=2)
    bad["ticks"] = None  # violates NOT NULL
    with _store_with_rows(tmp_path, []) as store:
        with pytest.raises(sqlite3.IntegrityError):
            store.write([_row(episode=1), bad])
        assert store.count() == 0


def test_the_world_configuration_is_kept_as_json(tmp_path):
    with _store_with_rows(tmp_path, []) as store:
        assert store.world_configs() == {"oreschu": ("h1", CONFIG)}
        assert store.meta()["base_seed"] == "0"


def test_another_world_configuration_is_refused_and_nothing_is_written(tmp_path):
    with _store_with_rows(tmp_path, [_row()]):
        pass
    with ResultsStore.open(tmp_path, create=True) as store:
        with pytest.raises(ResultsFileError, match=r"another oreschu configuration.*zones"):
            store.bind_world("oreschu", "h2", {"grid": 20, "zones": 12})
        assert store.world_configs() == {"oreschu": ("h1", CONFIG)}
        assert store.count() == 1


def test_another_base_seed_is_refused(tmp_path):
    with (
        _store_with_rows(tmp_path, []) as store,
        pytest.raises(ResultsFileError, match="base seed 0, not 5"),
    ):
        store.bind_base_seed(5)


def test_a_file_of_garbage_bytes_is_refused_and_left_untouched(tmp_path):
    garbage = bytes(range(256)) * 64
    (tmp_path / RESULTS_FILE).write_bytes(garbage)
    with pytest.raises(ResultsFileError, match="is not an rhtn results file") as info:
        ResultsStore.open(tmp_path, create=True)
    assert str(tmp_path / RESULTS_FILE) in str(info.value)
    assert (tmp_path / RESULTS_FILE).read_bytes() == garbage


def test_a_database_of_a_foreign_schema_is_refused_and_left_untouched(tmp_path):
    path = tmp_path / RESULTS_FILE
    db = sqlite3.connect(path)
    db.execute("CREATE TABLE measurements (id INTEGER PRIMARY KEY, value REAL)")
    db.execute("INSERT INTO measurements VALUES (1, 2.5)")
    db.commit()
    db.close()
    before = path.read_bytes()
    with pytest.raises(ResultsFileError, match="another kind.*measurements"):
        ResultsStore.open(tmp_path, create=True)
    assert path.read_bytes() == before


def test_a_results_file_of_another_schema_version_is_refused(tmp_path):
    with _store_with_rows(tmp_path, []):
        pass
    db = sqlite3.connect(tmp_path / RESULTS_FILE)
    db.execute("PRAGMA user_version=99")
    db.close()
    with pytest.raises(ResultsFileError, match="schema version 99"):
        ResultsStore.open(tmp_path)


def test_a_missing_results_file_is_refused_when_reading(tmp_path):
    with pytest.raises(ResultsFileError, match="no results in"):
        ResultsStore.open(tmp_path / "nowhere")
    assert not (tmp_path / "nowhere").exists()


def test_an_empty_file_becomes_a_results_file(tmp_path):
    (tmp_path / RESULTS_FILE).write_bytes(b"")
    with ResultsStore.open(tmp_path, create=True) as store:
        assert store.count() == 0
    with ResultsStore.open(tmp_path) as store:
        assert store.meta()["schema_version"] == "1"


def test_a_result_missing_a_measure_of_its_world_is_refused():
    spec = EpisodeSpec("monster", "adaptive", "0", 0, seed=1)
    with pytest.raises(Exception, match=r"lacks the measures \['gold', 'deaths'\]"):
        episode_row(spec, {"ticks": 3, "goals": 1, "discrepancies": 0}, "h")
    with pytest.raises(Exception, match="for seed 2, not 1"):
        episode_row(spec, {"ticks": 3, "goals": 1, "discrepancies": 0, "gold": 5,
                           "deaths": 0, "seed": 2}, "h")  # fmt: skip
    with pytest.raises(Exception, match="does not know"):
        episode_row(spec, {"ticks": 3, "goals": 1, "discrepancies": 0, "gold": 5,
                           "deaths": 0, "score": 2}, "h")  # fmt: skip


def test_the_refusal_of_another_configuration_says_how_to_continue_or_start_over(tmp_path):
    with _store_with_rows(tmp_path, [_row()]):
        pass
    with ResultsStore.open(tmp_path, create=True) as store, pytest.raises(ResultsFileError) as err:
        store.bind_world("oreschu", "h2", {"grid": 20, "zones": 12})
    message = str(err.value)
    assert "To add to it, sweep with the settings it was made with" in message
    assert "to start over, use another --out directory or delete" in message
