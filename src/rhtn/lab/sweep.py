"""A sweep: run the episodes of a grid that the results directory does not hold yet.

:func:`run_sweep` opens (or creates) ``DIR/results.sqlite``, checks that the file was
made under the same world configurations and base seed (refusing it otherwise, before
writing anything), runs only the missing episodes on the chosen backend, and stores each
finished chunk in one transaction. Running it again after a kill completes the grid; a
wider grid adds only its new episodes.
"""

from __future__ import annotations

import os
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from rhtn.errors import ConfigError
from rhtn.lab.executors import BACKENDS, EpisodeFn, chunk_size, chunked, run_chunks
from rhtn.lab.grid import Grid
from rhtn.lab.progress import progress_bar
from rhtn.lab.store import ResultsStore


@dataclass(frozen=True)
class SweepResult:
    """What a sweep did: the grid's size, how many episodes were stored before, how many
    it ran, and the wall-clock seconds it took."""

    path: Path
    total: int
    already_stored: int
    ran: int
    seconds: float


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

    from rhtn.worlds import make_config
    from rhtn.worlds.readings import SEMANTICS_VERSION
    from rhtn.worlds.strategies import Strategy

    overrides = overrides or {}
    out = {}
    for world in worlds:
        given = dict(overrides.get(world, {}))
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
        from rhtn import run_episode

        episode_fn = run_episode
    if workers is None:
        workers = os.cpu_count() or 1
    # Bad arguments fail before the results directory is touched.
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ConfigError(f"--workers must be at least 1, got {workers}")
    if backend not in BACKENDS:
        raise ConfigError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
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
        stored: set[tuple[str, str, str, int]] = set()
        for world, (config_hash, _) in configs.items():
            stored |= store.stored_keys(world, config_hash)
        missing = [spec for spec in grid.specs() if spec.key not in stored]
        already = len(grid) - len(missing)
        size = chunk_size(len(missing), workers, chunk)
        with progress_bar(len(grid), already, stream=stream, desc="episodes") as bar:

            def on_rows(rows: list[dict[str, Any]]) -> None:
                store.write(rows)
                bar.update(len(rows))

            run_chunks(
                list(chunked(missing, size)),
                on_rows,
                episode_fn=episode_fn,
                config_hashes={world: h for world, (h, _) in configs.items()},
                overrides=overrides,
                backend=backend,
                workers=workers,
                ray_address=ray_address,
            )
        path = store.path
    return SweepResult(path, len(grid), already, len(missing), time.perf_counter() - started)
