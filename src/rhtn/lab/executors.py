"""Run chunks of episodes serially, on a local process pool, or on a Ray cluster.

Every backend runs the same function on the same chunks, :func:`run_chunk`, and hands
each finished chunk's rows to a callback in the calling process: only the parent ever
writes the results file. Chunks are large enough (up to :data:`MAX_CHUNK` episodes) that
the cost of shipping a task is small next to running it, and at most a few per worker
are in flight, so memory stays bounded and a killed run loses little.

The episode function must be picklable (a top-level function, such as
:func:`rhtn.run_episode`) with the signature ``fn(world, agent, p, seed, **config)``.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from itertools import groupby
from typing import Any

from rhtn.errors import ConfigError
from rhtn.lab.grid import EpisodeSpec
from rhtn.lab.store import episode_row, world_measures

#: The backends :func:`run_chunks` knows.
BACKENDS: tuple[str, ...] = ("serial", "process", "ray")
#: The most episodes in one chunk: one task of a worker, one transaction of the store.
MAX_CHUNK = 200
# Chunks in flight per worker: enough to keep every worker busy while the parent writes.
_IN_FLIGHT_PER_WORKER = 2

EpisodeFn = Callable[..., Mapping[str, Any]]
RowsCallback = Callable[[list[dict[str, Any]]], None]


def run_chunk(
    episode_fn: EpisodeFn,
    specs: Sequence[EpisodeSpec],
    config_hashes: Mapping[str, str],
    overrides: Mapping[str, Mapping[str, Any]],
) -> list[dict[str, Any]]:
    """Run every episode of ``specs`` in order; returns their store rows.

    ``overrides[world]`` are the configuration keywords passed to the episode function;
    ``config_hashes[world]`` is recorded in each row. With the default episode function,
    :func:`rhtn.run_episode`, each run of consecutive episodes of one cell (world, agent,
    p) is played by :func:`rhtn.worlds.episode.run_episodes` on one world, built once:
    the same results, without building the world for every episode.
    """
    from rhtn.worlds.episode import run_episode, run_episodes

    rows: list[dict[str, Any]] = []
    measures: dict[str, tuple[str, ...]] = {}  # each world's, read once per chunk
    for (world, agent, p), cell in groupby(specs, key=_cell_of):
        run = list(cell)
        settings = overrides.get(world, {})
        results: Sequence[Mapping[str, Any]]
        if episode_fn is run_episode:
            results = run_episodes(world, agent, p, [s.seed for s in run], **settings)
        else:
            results = [episode_fn(world, agent, p, s.seed, **settings) for s in run]
        own = measures.get(world)
        if own is None:
            own = measures[world] = world_measures(world)
        config_hash = config_hashes[world]
        rows.extend(episode_row(spec, result, config_hash, measures=own)
                    for spec, result in zip(run, results, strict=True))
    return rows


def _cell_of(spec: EpisodeSpec) -> tuple[str, str, float]:
    """The cell an episode belongs to: what its world is built from (world, agent, p)."""
    return spec.world, spec.agent, spec.p_value


def _die_with_parent(parent: int) -> None:
    """Pool worker initializer: end this worker when the sweep's process dies.

    A parent killed with SIGKILL cannot shut its pool down, and the workers, blocked on
    the task queue, would wait forever. On Linux the kernel sends this worker SIGTERM
    when its parent dies (``PR_SET_PDEATHSIG``); elsewhere a daemon thread watches the
    parent's pid.
    """
    import os
    import signal

    if sys.platform.startswith("linux"):
        import ctypes

        try:
            libc = ctypes.CDLL(None, use_errno=True)
            pr_set_pdeathsig = 1
            if libc.prctl(pr_set_pdeathsig, int(signal.SIGTERM), 0, 0, 0) == 0:
                if os.getppid() != parent:  # it died before the call: nobody will signal
                    os._exit(1)
                return
        except (OSError, AttributeError):
            pass  # no prctl in this libc: watch instead
    import threading
    import time

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(1.0)
        os._exit(1)

    threading.Thread(target=watch, name="rhtn-parent-watch", daemon=True).start()


def chunk_size(episodes: int, workers: int, limit: int | None = None) -> int:
    """Episodes per chunk: about four chunks per worker, at most ``limit`` (default
    :data:`MAX_CHUNK`), at least one."""
    limit = MAX_CHUNK if limit is None else limit
    if limit < 1:
        raise ConfigError(f"--chunk must be at least 1, got {limit}")
    return max(1, min(limit, math.ceil(episodes / (4 * max(1, workers)))))


def chunked(specs: Sequence[EpisodeSpec], size: int) -> Iterator[list[EpisodeSpec]]:
    """``specs`` cut into consecutive lists of at most ``size``."""
    for start in range(0, len(specs), size):
        yield list(specs[start : start + size])


def run_chunks(
    chunks: Iterable[Sequence[EpisodeSpec]],
    on_rows: RowsCallback,
    *,
    episode_fn: EpisodeFn,
    config_hashes: Mapping[str, str],
    overrides: Mapping[str, Mapping[str, Any]] | None = None,
    backend: str = "process",
    workers: int = 1,
    ray_address: str | None = None,
) -> None:
    """Run every chunk on ``backend`` and call ``on_rows`` with each chunk's rows as it ends.

    ``chunks`` may be a lazy iterator: a chunk is taken from it only when a worker can
    start on it.

    Chunks may finish in any order; ``on_rows`` runs in this process, one chunk at a time.

    Raises:
        ConfigError: an unknown backend or a worker count below 1.
        MissingExtraError: the ray backend without Ray installed.
    """
    if backend not in BACKENDS:
        raise ConfigError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
    if workers < 1:
        raise ConfigError(f"--workers must be at least 1, got {workers}")
    overrides = overrides or {}
    args = (episode_fn, config_hashes, overrides)
    if backend == "serial" or (backend == "process" and workers == 1):
        # One worker gains nothing from a pool but its start-up cost.
        for chunk in chunks:
            on_rows(run_chunk(episode_fn, chunk, config_hashes, overrides))
    elif backend == "process":
        _run_process_pool(chunks, on_rows, args, workers)
    else:
        _run_ray(chunks, on_rows, args, workers, ray_address)


def _run_process_pool(
    chunks: Iterable[Sequence[EpisodeSpec]],
    on_rows: RowsCallback,
    args: tuple[EpisodeFn, Mapping[str, str], Mapping[str, Mapping[str, Any]]],
    workers: int,
) -> None:
    """The local process pool backend."""
    import concurrent.futures as cf
    import multiprocessing

    episode_fn, config_hashes, overrides = args
    # fork starts workers in milliseconds, and the sweep's progress bar runs no thread
    # (see rhtn.lab.progress) that a child could inherit mid-operation. Elsewhere
    # (macOS, Windows) fork is unsafe or absent, and spawn is the platform's default.
    method = "fork" if sys.platform.startswith("linux") else "spawn"
    context = multiprocessing.get_context(method)
    pending_chunks = iter(chunks)
    import os

    with cf.ProcessPoolExecutor(
        max_workers=workers,
        mp_context=context,
        initializer=_die_with_parent,
        initargs=(os.getpid(),),
    ) as pool:
        in_flight: set[cf.Future[list[dict[str, Any]]]] = set()
        try:
            while True:
                while len(in_flight) < workers * _IN_FLIGHT_PER_WORKER:
                    chunk = next(pending_chunks, None)
                    if chunk is None:
                        break
                    in_flight.add(
                        pool.submit(run_chunk, episode_fn, chunk, config_hashes, overrides)
                    )
                if not in_flight:
                    return
                done, in_flight = cf.wait(in_flight, return_when=cf.FIRST_COMPLETED)
                for future in done:
                    on_rows(future.result())
        except BaseException:
            for future in in_flight:
                future.cancel()
            raise


def _check_reachable(address: str, timeout: float = 5.0) -> None:
    """Fail fast, with one clear message, when nothing listens at a ``host:port`` address.

    Ray itself retries an unreachable cluster for minutes before it gives up. Addresses
    that are not ``[ray://]host:port`` (such as ``auto``) are left to Ray.
    """
    import socket

    target = address.removeprefix("ray://")
    host, sep, port = target.rpartition(":")
    if not sep or not host or not port.isdigit():
        return
    try:
        with socket.create_connection((host.strip("[]"), int(port)), timeout=timeout):
            pass
    except OSError as err:
        raise ConfigError(
            f"cannot reach a Ray cluster at --ray-address {address}: {err} (start one with "
            f"`ray start --head`, or leave out --ray-address to start a local Ray)"
        ) from None


def _run_ray(
    chunks: Iterable[Sequence[EpisodeSpec]],
    on_rows: RowsCallback,
    args: tuple[EpisodeFn, Mapping[str, str], Mapping[str, Mapping[str, Any]]],
    workers: int,
    ray_address: str | None,
) -> None:
    """The Ray backend: chunks as remote tasks on ``ray_address`` or on a local Ray.

    A local Ray is started for the run with ``workers`` CPUs and shut down after it; an
    already initialised Ray (or a cluster at ``ray_address``) is used as it is.
    """
    from rhtn.extras import require

    require("ray", "--backend ray")
    import ray
    started_here = False
    if not ray.is_initialized():
        if ray_address:
            _check_reachable(ray_address)
        try:
            if ray_address:
                # Ray annotates logging_level as int, but takes a level name too (its
                # own default is the string "info").
                ray.init(
                    address=ray_address,
                    logging_level="error",  # type: ignore[arg-type]
                    log_to_driver=False,
                )
            else:
                ray.init(
                    num_cpus=workers,
                    include_dashboard=False,
                    logging_level="error",  # type: ignore[arg-type]  # as above
                    log_to_driver=False,
                )
        except (ConnectionError, RuntimeError, ValueError) as err:
            where = ray_address or "a local Ray instance"
            raise ConfigError(f"cannot start or reach Ray at {where}: {err}") from None
        started_here = True
    try:
        remote_chunk = ray.remote(run_chunk)
        episode_fn, config_hashes, overrides = args
        # Put the shared arguments in the object store once, not once per chunk.
        fn_ref = ray.put(episode_fn)
        hashes_ref = ray.put(config_hashes)
        overrides_ref = ray.put(overrides)
        capacity = max(workers, int(ray.cluster_resources().get("CPU", workers)))
        pending_chunks = iter(chunks)
        in_flight: list[Any] = []
        while True:
            while len(in_flight) < capacity * _IN_FLIGHT_PER_WORKER:
                chunk = next(pending_chunks, None)
                if chunk is None:
                    break
                in_flight.append(remote_chunk.remote(fn_ref, chunk, hashes_ref, overrides_ref))
            if not in_flight:
                return
            done, in_flight = ray.wait(in_flight, num_returns=1)
            for ref in done:
                on_rows(ray.get(ref))
    finally:
        if started_here:
            ray.shutdown()
