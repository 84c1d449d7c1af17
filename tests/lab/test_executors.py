"""Executors: chunking, and the same rows from the serial and the process-pool backends.

The episode function here is a small deterministic one of the test's own, so the
executors are tested apart from the worlds; the sweep tests run the real worlds on
every backend, Ray included.
"""

import random

import pytest

from rhtn.errors import ConfigError
from rhtn.lab.executors import MAX_CHUNK, chunk_size, chunked, run_chunk, run_chunks
from rhtn.lab.grid import Grid


def seeded_episode(world, agent, p, seed, **config):
    """A deterministic stand-in for an episode: numbers drawn from the seed and p."""
    rng = random.Random(f"{seed}:{agent}:{p}")
    return {"domain": world, "agent": agent, "p": p, "seed": seed,
            "ticks": rng.randrange(1, 200), "goals": rng.randrange(6),
            "penalty": rng.randrange(300) + config.get("extra", 0),
            "discrepancies": rng.randrange(8)}  # fmt: skip


def _grid():
    return Grid(("oreschu",), ("compliant", "adaptive"), (0.0, 0.25, 0.5), 7, base_seed=3)


def _run(backend, workers, size=5, overrides=None):
    specs = list(_grid().specs())
    batches = []
    run_chunks(
        list(chunked(specs, size)),
        batches.append,
        episode_fn=seeded_episode,
        config_hashes={"oreschu": "h"},
        overrides=overrides,
        backend=backend,
        workers=workers,
    )
    return batches


def test_chunk_size_aims_at_four_chunks_a_worker_within_bounds():
    assert chunk_size(6600, 2) == MAX_CHUNK
    assert chunk_size(80, 2) == 10
    assert chunk_size(3, 8) == 1
    assert chunk_size(6600, 1, limit=50) == 50
    with pytest.raises(ConfigError, match="--chunk"):
        chunk_size(10, 1, limit=0)


def test_chunked_keeps_order_and_covers_everything():
    specs = list(_grid().specs())
    chunks = list(chunked(specs, 4))
    assert [s for c in chunks for s in c] == specs
    assert max(len(c) for c in chunks) == 4


def test_process_pool_gives_the_same_rows_as_serial():
    serial = _run("serial", 1)
    pooled = _run("process", 2)
    rows = sorted(tuple(sorted(r.items())) for b in serial for r in b)
    assert rows == sorted(tuple(sorted(r.items())) for b in pooled for r in b)
    assert len(rows) == len(_grid())
    assert max(len(b) for b in pooled) <= 5  # each callback gets one chunk


def test_overrides_reach_the_episode_function():
    plain = run_chunk(seeded_episode, list(_grid().specs())[:1], {"oreschu": "h"}, {})
    extra = run_chunk(
        seeded_episode, list(_grid().specs())[:1], {"oreschu": "h"}, {"oreschu": {"extra": 1000}}
    )
    assert extra[0]["penalty"] == plain[0]["penalty"] + 1000


def test_unknown_backend_and_bad_worker_count_are_refused():
    with pytest.raises(ConfigError, match="unknown backend 'dask'"):
        _run("dask", 1)
    with pytest.raises(ConfigError, match="--workers must be at least 1"):
        _run("process", 0)


def test_an_error_in_a_worker_reaches_the_caller():
    def on_rows(rows):
        raise AssertionError("never called")

    with pytest.raises(KeyError):
        run_chunks(
            [list(_grid().specs())[:2]],
            on_rows,
            episode_fn=seeded_episode,
            config_hashes={},  # no hash for oreschu: the worker fails
            backend="process",
            workers=2,
        )


def test_an_unreachable_ray_address_fails_fast_with_one_message():
    pytest.importorskip("ray")
    import socket

    with socket.socket() as free:  # a port nothing listens on once closed
        free.bind(("127.0.0.1", 0))
        port = free.getsockname()[1]
    with pytest.raises(
        ConfigError, match=f"cannot reach a Ray cluster at --ray-address 127.0.0.1:{port}"
    ):
        run_chunks(
            [list(_grid().specs())[:1]],
            lambda rows: None,
            episode_fn=seeded_episode,
            config_hashes={"oreschu": "h"},
            backend="ray",
            workers=1,
            ray_address=f"127.0.0.1:{port}",
        )
