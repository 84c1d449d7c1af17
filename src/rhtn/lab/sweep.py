"""A sweep: run the episodes of a grid that the results directory does not hold yet.

:func:`run_sweep` opens (or creates) ``DIR/results.sqlite``, checks that the file was
made under the same world configurations and base seed (refusing it otherwise, before
writing anything), runs only the missing episodes on the chosen backend, and stores each
finished chunk in one transaction. Running it again after a kill completes the grid; a
wider grid adds only its new episodes.

The grid is never built whole: chunks are cut lazily, one block of episodes of one
(world, agent, p) at a time, so memory is bounded by the chunks in flight, not by the
grid. Before it runs a chunk, a sweep claims it in the results file
(:meth:`~rhtn.lab.store.ResultsStore.claim`): sweeps sharing one directory split the work,
a chunk claimed by a live sweep is skipped and looked at again once the rest is done, and
a chunk claimed by a process that died is taken over.
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from rhtn.errors import ConfigError
from rhtn.lab.executors import BACKENDS, EpisodeFn, chunk_size, run_chunks
from rhtn.lab.grid import EpisodeSpec, Grid, world_seed
from rhtn.lab.progress import progress_bar
from rhtn.lab.store import ClaimOwner, ResultsStore

#: Seconds between two looks at chunks that other sweeps hold.
CLAIM_POLL_SECONDS = 0.5

# One block of episodes of one (world, agent, p): (world, agent, p, first, stop).
_Block = tuple[str, str, str, int, int]


@dataclass(frozen=True)
class SweepResult:
    """What a sweep did: the grid's size, how many episodes were stored before, how many
    it ran, and the wall-clock seconds it took."""

    path: Path
    total: int
    already_stored: int
    ran: int
    seconds: float
    by_others: int = 0
    """Episodes of the grid that other sweeps sharing the file stored meanwhile."""


#: Options of the agents rather than of the world: passed to the episode function beside
#: the world's settings, and hashed with them, so that rows of different agent options
#: never share a configuration hash.
AGENT_OPTIONS: tuple[str, ...] = ("lookahead",)


def world_configs(
    worlds: tuple[str, ...], overrides: Mapping[str, Mapping[str, Any]] | None = None
) -> dict[str, tuple[str, dict[str, Any]]]:
    """world -> (config hash, settings) from :func:`rhtn.worlds.make_config`.

    ``p`` is left out of both: it is what a sweep varies, recorded in every row. The
    settings record the worlds' semantics version under ``semantics`` (the hash holds it
    already), so that a results file of other rules is refused by name. Agent
    options (:data:`AGENT_OPTIONS`, e.g. ``lookahead``) are recorded under
    ``agent_options`` and change the hash; without them the hash is the world
    configuration's own.
    """
    import hashlib
    import json

    from rhtn.lab.hddl_world import HDDL_WORLD
    from rhtn.lab.hddl_world import world_config as hddl_world_config
    from rhtn.worlds import make_config
    from rhtn.worlds.readings import SEMANTICS_VERSION
    from rhtn.worlds.strategies import Strategy

    overrides = overrides or {}
    out = {}
    for world in worlds:
        given = dict(overrides.get(world, {}))
        if world == HDDL_WORLD:  # its settings name files: lab.hddl_world hashes them
            out[world] = hddl_world_config(given)
            continue
        if "p" in given:
            raise ConfigError(f"{world}: p is swept (--p), it cannot be a fixed setting")
        options = {name: given.pop(name) for name in AGENT_OPTIONS if name in given}
        if "lookahead" in options:
            Strategy(lookahead=options["lookahead"])  # a bad lookahead fails before any run
        config = make_config(world, **given)
        settings = config.to_dict()
        settings.pop("p", None)
        settings["semantics"] = SEMANTICS_VERSION
        config_hash = config.config_hash()
        if options:
            settings["agent_options"] = options
            text = json.dumps({"world": config_hash, "agents": options}, sort_keys=True)
            config_hash = hashlib.sha256(text.encode()).hexdigest()
        out[world] = (config_hash, settings)
    return out


def run_sweep(
    grid: Grid,
    out: str | Path,
    *,
    backend: str = "process",
    workers: int | None = None,
    ray_address: str | None = None,
    chunk: int | None = None,
    episode_fn: EpisodeFn | None = None,
    overrides: Mapping[str, Mapping[str, Any]] | None = None,
    stream: IO[str] | None = None,
) -> SweepResult:
    """Run every episode of ``grid`` not yet in ``out/results.sqlite`` and store it.

    Args:
        grid: what to run.
        out: the results directory (created if missing).
        backend: ``serial``, ``process`` or ``ray``.
        workers: processes (or local Ray CPUs); default ``os.cpu_count()``.
        ray_address: a Ray cluster to use instead of a local Ray.
        chunk: the most episodes per task and per transaction (default: automatic, at
            most :data:`rhtn.lab.executors.MAX_CHUNK`).
        episode_fn: the episode function (default :func:`rhtn.run_episode`).
        overrides: per world, configuration keywords for ``make_config`` and the episode
            function; they change the configuration hash.
        stream: where the progress bar goes (default stderr; quiet unless a terminal).

    Raises:
        ResultsFileError: the results file is corrupt, foreign, or of another
            configuration or base seed; nothing was written to it.
        ConfigError: a bad backend or worker count, or Ray missing.
    """
    if episode_fn is None:
        from rhtn.worlds.episode import run_episode

        episode_fn = run_episode
    if workers is None:
        workers = os.cpu_count() or 1
    # Bad arguments fail before the results directory is touched.
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ConfigError(f"--workers must be at least 1, got {workers}")
    if backend not in BACKENDS:
        raise ConfigError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
    if ray_address is not None and backend != "ray":
        raise ConfigError(
            f"--ray-address is for the ray backend, not {backend}: add --backend ray or "
            f"leave --ray-address out"
        )
    if chunk is not None:
        chunk_size(1, 1, chunk)  # validates it
    configs = world_configs(grid.worlds, overrides)
    started = time.perf_counter()
    with ResultsStore.open(out, create=True) as store:
        # Check everything before recording anything, so a refusal writes nothing.
        store.check_base_seed(grid.base_seed)
        for world, (config_hash, config) in configs.items():
            store.check_world(world, config_hash, config)
        store.bind_base_seed(grid.base_seed)
        for world, (config_hash, config) in configs.items():
            store.bind_world(world, config_hash, config)
        hashes = {world: h for world, (h, _) in configs.items()}
        already = _count_stored(store, grid, hashes)
        size = min(chunk_size(len(grid) - already, workers, chunk), grid.episodes)
        owner = ClaimOwner.this_process()
        ran = 0
        with progress_bar(len(grid), already, stream=stream, desc="episodes") as bar:

            def on_rows(rows: list[dict[str, Any]]) -> None:
                nonlocal ran
                store.write(rows, release=owner)
                ran += len(rows)
                bar.update(len(rows))

            def run(blocks: Iterator[_Block], held: list[_Block]) -> None:
                run_chunks(
                    _claimed_chunks(store, grid, hashes, owner, blocks, held),
                    on_rows,
                    episode_fn=episode_fn,
                    config_hashes=hashes,
                    overrides=overrides,
                    backend=backend,
                    workers=workers,
                    ray_address=ray_address,
                )

            try:
                held: list[_Block] = []
                run(_blocks(grid, size), held)
                # What other sweeps held: wait until each is stored or its sweep is gone.
                while held:
                    waiting: list[_Block] = []
                    run(iter(held), waiting)
                    if len(waiting) == len(held):
                        time.sleep(CLAIM_POLL_SECONDS)
                    held = waiting
            finally:
                store.release_claims(owner)
        others = _count_stored(store, grid, hashes) - already - ran
        path = store.path
    return SweepResult(
        path, len(grid), already, ran, time.perf_counter() - started, max(others, 0)
    )


def _count_stored(store: ResultsStore, grid: Grid, hashes: Mapping[str, str]) -> int:
    """How many episodes of ``grid`` the store holds."""
    return sum(
        store.count_stored(world, hashes[world], grid.agents, grid.p_keys, grid.episodes)
        for world in grid.worlds
    )


def _blocks(grid: Grid, size: int) -> Iterator[_Block]:
    """The grid's episodes in blocks of at most ``size``, in grid order, one cell at a time."""
    for world in grid.worlds:
        for agent in grid.agents:
            for p in grid.p_keys:
                for first in range(0, grid.episodes, size):
                    yield world, agent, p, first, min(first + size, grid.episodes)


def _claimed_chunks(
    store: ResultsStore,
    grid: Grid,
    hashes: Mapping[str, str],
    owner: ClaimOwner,
    blocks: Iterator[_Block],
    held: list[_Block],
) -> Iterator[list[EpisodeSpec]]:
    """The episodes still missing of each block this sweep could claim, as one chunk each.

    Blocks another live sweep holds are appended to ``held``; blocks fully stored are
    skipped. A block is claimed only when its chunk is about to be run, so a sweep never
    holds more than its chunks in flight.
    """
    for block in blocks:
        world, agent, p, first, stop = block
        stored = store.claim(world, hashes[world], agent, p, first, stop, owner)
        if stored is None:
            held.append(block)
        elif len(stored) < stop - first:
            yield [
                EpisodeSpec(world, agent, p, k, world_seed(grid.base_seed, world, k))
                for k in range(first, stop)
                if k not in stored
            ]

