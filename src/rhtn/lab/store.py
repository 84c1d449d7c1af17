"""The results store: ``DIR/results.sqlite``, one row per episode.

Tables:

- ``episodes``: world, agent, p (canonical text, see :func:`rhtn.lab.grid.p_key`),
  episode index, config hash, world seed, tick count and every measure (NULL where a
  world lacks it). Primary key ``(world, agent, p, episode, config_hash)``.
- ``extra_measures``: made when first needed, the measures of a world beyond the columns
  of ``episodes`` (a plugin world's, :mod:`rhtn.worlds.plugins`), one row per episode and
  measure, under the episode's key.
- ``worlds``: the configuration of each world swept into this file, as JSON, and its
  hash. A file holds one configuration per world; a sweep under another is refused.
- ``meta``: the base seed, the schema version and the rhtn version that made the file.
- ``claims``: the chunks of episodes that running sweeps have taken on, so that sweeps
  sharing one file split the work instead of each running all of it (see
  :meth:`ResultsStore.claim`). It holds no results and is left out of the schema version:
  a file is usable with or without it, and it is empty when no sweep runs.

Creating the file is race-free: sweeps started at once take SQLite's write lock in turn,
and only the first one finds the file empty and makes its tables. A file of 0 bytes is an
empty SQLite database: ``rhtn sweep`` makes it a results file (it holds nothing that
could be lost), while readers (``rhtn report``, ``rhtn plot``) refuse it as "an empty
database with no results".

The file carries SQLite's ``application_id`` (``RHTN``) and ``user_version`` (the schema
version), so a foreign database is told apart from an empty one before anything is
written to it. Writes go in explicit transactions of one batch each, in WAL mode with
``synchronous=FULL``: a process killed at any moment (SIGKILL included) loses at most the
batch it had not committed, and the file stays consistent.
"""

from __future__ import annotations

import json
import os
import socket
import sqlite3
import time
import uuid
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rhtn.errors import RhtnError
from rhtn.lab.grid import EpisodeSpec
from rhtn.lab.measures import MEASURE_COLUMNS, RESULT_KEYS

#: The file name of the store inside a results directory.
RESULTS_FILE = "results.sqlite"
#: SQLite's application_id of an rhtn results file: the bytes "RHTN".
APPLICATION_ID = int.from_bytes(b"RHTN", "big")
#: The version of the schema below; a file of another version is refused, not migrated.
SCHEMA_VERSION = 1

_KEY_COLUMNS = ("world", "agent", "p", "episode", "config_hash")
_ROW_COLUMNS = (*_KEY_COLUMNS, "seed", "ticks", *MEASURE_COLUMNS)

# One statement each: they run inside one transaction with the header pragmas, so a
# kill during creation leaves either an empty database or a complete results file.
_SCHEMA: tuple[str, ...] = (
    "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL)",
    "CREATE TABLE worlds (world TEXT PRIMARY KEY, config_hash TEXT NOT NULL, "
    "config_json TEXT NOT NULL)",
    "CREATE TABLE episodes (world TEXT NOT NULL, agent TEXT NOT NULL, p TEXT NOT NULL, "
    "episode INTEGER NOT NULL, config_hash TEXT NOT NULL, seed INTEGER NOT NULL, "
    f"ticks INTEGER NOT NULL, {', '.join(f'{m} NUMERIC' for m in MEASURE_COLUMNS)}, "
    f"PRIMARY KEY ({', '.join(_KEY_COLUMNS)})) WITHOUT ROWID",
)
_EXPECTED_TABLES = {"meta", "worlds", "episodes"}
# Made by the first write of a measure beyond the episodes columns, so that files of the
# paper's worlds keep exactly their schema.
_EXTRA_TABLE = (
    "CREATE TABLE IF NOT EXISTS extra_measures (world TEXT NOT NULL, agent TEXT NOT NULL, "
    "p TEXT NOT NULL, episode INTEGER NOT NULL, config_hash TEXT NOT NULL, "
    f"measure TEXT NOT NULL, value NUMERIC, PRIMARY KEY ({', '.join(_KEY_COLUMNS)}, measure)) "
    "WITHOUT ROWID"
)


def world_measures(world: str) -> tuple[str, ...]:
    """The measures a registered world's results must hold; none for an unknown world."""
    from rhtn.lab.measures import world_info

    info = world_info(world)
    return () if info is None else info.measure_keys
_CLAIMS_TABLE = (
    "CREATE TABLE IF NOT EXISTS claims (world TEXT NOT NULL, config_hash TEXT NOT NULL, "
    "agent TEXT NOT NULL, p TEXT NOT NULL, first INTEGER NOT NULL, stop INTEGER NOT NULL, "
    "token TEXT NOT NULL, host TEXT NOT NULL, pid INTEGER NOT NULL, started TEXT NOT NULL, "
    "claimed_at REAL NOT NULL, PRIMARY KEY (world, config_hash, agent, p, first))"
)
_OVERLAPPING = (
    "world = ? AND config_hash = ? AND agent = ? AND p = ? AND first < ? AND stop > ?"
)
#: Seconds after which a claim left by a process on another host is taken over (its
#: liveness cannot be checked from here); claims of this host's processes are taken
#: over as soon as their process is gone.
CLAIM_STALE_SECONDS = 3600.0


@dataclass(frozen=True)
class ClaimOwner:
    """The sweep that holds claims: its host, process id and start time, and a token.

    The start time tells a live process from a later one that reuses a dead one's id.
    """

    host: str
    pid: int
    started: str
    token: str

    @classmethod
    def this_process(cls) -> ClaimOwner:
        """A new owner for a sweep run by this process."""
        pid = os.getpid()
        return cls(socket.gethostname(), pid, _process_start(pid) or "", uuid.uuid4().hex)


def _process_start(pid: int) -> str | None:
    """The start time of process ``pid`` (Linux: /proc/PID/stat field 22), None if unknown.

    Also None for a zombie: a killed process whose parent has not yet reaped it.
    """
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii", errors="replace") as handle:
            fields = handle.read().rpartition(")")[2].split()
    except OSError:
        return None
    if not fields or fields[0] == "Z" or len(fields) < 20:
        return None
    return fields[19]


def _claim_is_live(host: str, pid: int, started: str, claimed_at: float, now: float) -> bool:
    """True while the process that made a claim may still be running it."""
    if host != socket.gethostname():
        return now - claimed_at < CLAIM_STALE_SECONDS
    if os.path.isdir("/proc"):
        return started != "" and _process_start(pid) == started
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


class ResultsFileError(RhtnError):
    """A results file that cannot be used: missing, corrupt, foreign, or made under another
    configuration. Nothing in the file has been changed when this is raised."""


def episode_row(
    spec: EpisodeSpec,
    result: Mapping[str, Any],
    config_hash: str,
    *,
    measures: tuple[str, ...] | None = None,
) -> dict[str, Any]:
    """The store row of one episode from the result of the episode function.

    ``measures`` are the world's own (:func:`world_measures`), read from the registry
    when not given: a chunk of episodes reads them once per world, not once per row.

    Raises:
        RhtnError: the result is not a mapping, lacks ``ticks`` or a measure of its world,
            has a measure the store does not know, or answers for another agent or seed.
    """
    if not isinstance(result, Mapping):
        raise RhtnError(f"episode {spec.key}: the episode function returned {type(result)!r}")
    if "ticks" not in result:
        raise RhtnError(f"{_where(spec)}: the result has no 'ticks'")
    own = world_measures(spec.world) if measures is None else measures
    unknown = set(result) - _KNOWN_KEYS - set(own)
    if unknown:
        raise RhtnError(
            f"{_where(spec)}: the result has measures the store does not know: "
            f"{sorted(unknown)}"
        )
    missing = [m for m in own if m not in result]
    if missing:
        raise RhtnError(f"{_where(spec)}: the result lacks the measures {missing}")
    for key, expected in (("agent", spec.agent), ("seed", spec.seed)):
        if key in result and result[key] != expected:
            raise RhtnError(
                f"{_where(spec)}: the result is for {key} {result[key]!r}, not {expected!r}"
            )
    row: dict[str, Any] = {
        "world": spec.world,
        "agent": spec.agent,
        "p": spec.p,
        "episode": spec.episode,
        "config_hash": config_hash,
        "seed": spec.seed,
        "ticks": int(result["ticks"]),
    }
    for measure in MEASURE_COLUMNS:
        row[measure] = result.get(measure)
    extra = {m: result[m] for m in own if m not in MEASURE_COLUMNS}
    if extra:
        row["extra"] = extra
    return row


# What every result may hold besides its world's own measures.
_KNOWN_KEYS = RESULT_KEYS | frozenset(MEASURE_COLUMNS)


def _where(spec: EpisodeSpec) -> str:
    """The episode, for messages: ``episode oreschu/adaptive/p=0.1/#7``."""
    return f"episode {spec.world}/{spec.agent}/p={spec.p}/#{spec.episode}"


def _jsonable(config: Mapping[str, Any]) -> dict[str, Any]:
    """``config`` as it reads back from JSON (tuples become lists), for comparisons."""
    return json.loads(json.dumps(dict(config), sort_keys=True))


class ResultsStore:
    """The SQLite results file of one results directory.

    Open it with :meth:`open`; use it as a context manager or call :meth:`close`.
    """

    def __init__(self, path: Path, connection: sqlite3.Connection) -> None:
        self.path = path
        self._db = connection
        # The claims table is made by the first claim, so opening a file (and a sweep
        # that is then refused) changes nothing in it.
        self._claims_ready = False

    # -- opening -------------------------------------------------------------------

    @classmethod
    def open(cls, directory: str | Path, *, create: bool = False) -> ResultsStore:
        """Open ``directory/results.sqlite``; with ``create``, make it (and the directory).

        Raises:
            ResultsFileError: the file is missing (without ``create``), not a database,
                a database of another schema, or damaged. The file is left as it was.
        """
        directory = Path(directory)
        path = directory / RESULTS_FILE
        if path.exists() and not path.is_file():
            raise ResultsFileError(f"{path} is not a file")
        if not path.exists():
            if not create:
                raise ResultsFileError(
                    f"no results in {directory}: {path} does not exist "
                    f"(run `rhtn sweep --out {directory}` first)"
                )
            try:
                directory.mkdir(parents=True, exist_ok=True)
            except OSError as err:
                raise ResultsFileError(f"cannot create {directory}: {err}") from None
        try:
            # Autocommit mode: every write below is in an explicit BEGIN ... COMMIT.
            db = sqlite3.connect(path, isolation_level=None, timeout=30)
        except sqlite3.Error as err:
            raise ResultsFileError(f"cannot open {path}: {err}") from None
        try:
            cls._check_or_create(path, db, create)
        except BaseException:
            db.close()
            raise
        return cls(path, db)

    @staticmethod
    def _check_or_create(path: Path, db: sqlite3.Connection, create: bool) -> None:
        """Verify that ``db`` is an rhtn results file, or make an empty database one.

        Only reads until the file is known to be either ours or empty: a foreign or
        damaged file is never written to.
        """
        refuse = f"{path} is not an rhtn results file"
        try:
            # One read transaction: a sweep creating the file meanwhile is seen either
            # not at all or whole, never as tables without their application_id.
            db.execute("BEGIN")
            app_id = db.execute("PRAGMA application_id").fetchone()[0]
            version = db.execute("PRAGMA user_version").fetchone()[0]
            tables = {
                name
                for (name,) in db.execute(
                    "SELECT name FROM sqlite_master WHERE type IN ('table', 'view')"
                )
            }
        except sqlite3.DatabaseError as err:
            raise ResultsFileError(f"{refuse} ({err}); it was left untouched") from None
        finally:
            if db.in_transaction:
                db.execute("ROLLBACK")
        if app_id == 0 and not tables:
            if not create:
                raise ResultsFileError(f"{path} is an empty database with no results")
            from rhtn.version import __version__

            try:
                db.execute("BEGIN IMMEDIATE")
                # Another sweep may have made the file while this one waited for the lock.
                made = db.execute("SELECT count(*) FROM sqlite_master").fetchone()[0] > 0
                if not made:
                    for statement in _SCHEMA:
                        db.execute(statement)
                    db.executemany(
                        "INSERT INTO meta (key, value) VALUES (?, ?)",
                        [
                            ("schema_version", str(SCHEMA_VERSION)),
                            ("created_by", f"rhtn {__version__}"),
                        ],
                    )
                    db.execute(f"PRAGMA application_id={APPLICATION_ID}")
                    db.execute(f"PRAGMA user_version={SCHEMA_VERSION}")
                db.execute("COMMIT")
            except sqlite3.Error as err:
                raise ResultsFileError(f"cannot create the results file {path}: {err}") from None
            if made:  # then check it as any other file
                ResultsStore._check_or_create(path, db, create)
                return
        elif app_id != APPLICATION_ID:
            what = f"tables {', '.join(sorted(tables))}" if tables else "no tables"
            raise ResultsFileError(
                f"{refuse}: it is an SQLite database of another kind ({what}); it was left "
                f"untouched (use another --out directory)"
            )
        elif version != SCHEMA_VERSION:
            raise ResultsFileError(
                f"{path} uses results schema version {version}, this rhtn reads version "
                f"{SCHEMA_VERSION}; it was left untouched (use another --out directory)"
            )
        elif not tables >= _EXPECTED_TABLES:
            raise ResultsFileError(
                f"{path} is damaged: it lacks the tables "
                f"{', '.join(sorted(_EXPECTED_TABLES - tables))}; it was left untouched"
            )
        try:
            columns = [row[1] for row in db.execute("PRAGMA table_info(episodes)")]
            if columns != list(_ROW_COLUMNS):
                raise ResultsFileError(
                    f"{path} is damaged: its episodes table has the columns {columns}, "
                    f"expected {list(_ROW_COLUMNS)}; it was left untouched"
                )
            problems = [row[0] for row in db.execute("PRAGMA quick_check")]
            if problems != ["ok"]:
                raise ResultsFileError(
                    f"{path} is damaged ({'; '.join(problems[:3])}); it was left untouched"
                )
            db.execute("PRAGMA journal_mode=WAL")
            # FULL: a committed batch survives even a power cut, not only a SIGKILL.
            db.execute("PRAGMA synchronous=FULL")
        except sqlite3.DatabaseError as err:
            raise ResultsFileError(f"{path} is damaged ({err}); it was left untouched") from None

    # -- context -------------------------------------------------------------------

    def close(self) -> None:
        """Close the file (checkpointing its write-ahead log)."""
        self._db.close()

    def __enter__(self) -> ResultsStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @contextmanager
    def _transaction(self) -> Iterator[sqlite3.Connection]:
        """One write transaction: committed whole, or rolled back whole."""
        try:
            self._db.execute("BEGIN IMMEDIATE")
        except sqlite3.Error as err:
            raise ResultsFileError(f"cannot write {self.path}: {err}") from None
        try:
            yield self._db
        except BaseException:
            self._db.execute("ROLLBACK")
            raise
        try:
            self._db.execute("COMMIT")
        except sqlite3.Error as err:
            raise ResultsFileError(f"cannot write {self.path}: {err}") from None

    # -- metadata ------------------------------------------------------------------

    def meta(self) -> dict[str, str]:
        """The ``meta`` table as a dict."""
        return dict(self._db.execute("SELECT key, value FROM meta"))

    def check_base_seed(self, base_seed: int) -> None:
        """Refuse a base seed other than the one recorded; writes nothing.

        Rows are keyed without the seed, so two base seeds in one file would mix maps.
        """
        stored = self.meta().get("base_seed")
        if stored is not None and stored != str(base_seed):
            raise ResultsFileError(
                f"{self.path} holds episodes of base seed {stored}, not {base_seed}; it was "
                f"left untouched (use --seed {stored} or another --out directory)"
            )

    def bind_base_seed(self, base_seed: int) -> None:
        """Record the sweep's base seed, or refuse one that differs from the recorded one."""
        self.check_base_seed(base_seed)
        if "base_seed" not in self.meta():
            with self._transaction() as db:
                # Another sweep may record its seed between the check and this insert.
                db.execute(
                    "INSERT INTO meta (key, value) VALUES ('base_seed', ?) ON CONFLICT DO NOTHING",
                    (str(base_seed),),
                )
            self.check_base_seed(base_seed)

    def world_configs(self) -> dict[str, tuple[str, dict[str, Any]]]:
        """world -> (config hash, config) of every world swept into this file."""
        out = {}
        for world, config_hash, config_json in self._db.execute(
            "SELECT world, config_hash, config_json FROM worlds ORDER BY world"
        ):
            try:
                out[world] = (config_hash, json.loads(config_json))
            except json.JSONDecodeError as err:
                raise ResultsFileError(
                    f"{self.path} is damaged: the configuration of {world!r} is not JSON ({err})"
                ) from None
        return out

    def check_world(self, world: str, config_hash: str, config: Mapping[str, Any]) -> None:
        """Refuse ``world`` under a configuration other than the recorded one; writes nothing.

        Raises:
            ResultsFileError: the file holds ``world`` under another configuration hash,
                naming the settings that differ.
        """
        stored = self.world_configs().get(world)
        if stored is None or stored[0] == config_hash:
            return
        stored_hash, stored_config = stored
        changed = sorted(
            key
            for key in set(stored_config) | set(config)
            if key != "semantics"
            and stored_config.get(key, "<absent>") != _jsonable(config).get(key, "<absent>")
        )
        # Files from before the semantics version was recorded are version 1.
        old, new = stored_config.get("semantics", 1), config.get("semantics", 1)
        if old != new:
            settings = f" (and the settings {', '.join(changed)})" if changed else ""
            raise ResultsFileError(
                f"{self.path} holds {world} episodes made under the worlds' semantics "
                f"version {old}, and this rhtn runs version {new}{settings}; results of "
                f"other rules are never mixed, so it was left untouched. Start over in "
                f"another --out directory, or delete {self.path} to rerun there"
            )
        detail = f"; differing settings: {', '.join(changed)}" if changed else ""
        raise ResultsFileError(
            f"{self.path} was made under another {world} configuration (hash {stored_hash}, "
            f"this run has {config_hash}{detail}); it was left untouched. To add to it, sweep "
            f"with the settings it was made with; to start over, use another --out directory "
            f"or delete {self.path}"
        )

    def bind_world(self, world: str, config_hash: str, config: Mapping[str, Any]) -> None:
        """Record ``world``'s configuration, or refuse one that differs from the recorded one."""
        self.check_world(world, config_hash, config)
        if world not in self.world_configs():
            with self._transaction() as db:
                # Another sweep may record the world between the check and this insert.
                db.execute(
                    "INSERT INTO worlds (world, config_hash, config_json) VALUES (?, ?, ?) "
                    "ON CONFLICT DO NOTHING",
                    (world, config_hash, json.dumps(_jsonable(config), sort_keys=True)),
                )
            self.check_world(world, config_hash, config)

    # -- episodes ------------------------------------------------------------------

    def stored_keys(self, world: str, config_hash: str) -> set[tuple[str, str, str, int]]:
        """``(world, agent, p, episode)`` of every episode stored for this configuration."""
        return {
            (world, agent, p, episode)
            for agent, p, episode in self._db.execute(
                "SELECT agent, p, episode FROM episodes WHERE world = ? AND config_hash = ?",
                (world, config_hash),
            )
        }

    def write(self, rows: Sequence[Mapping[str, Any]], *, release: ClaimOwner | None = None) -> int:
        """Store ``rows`` (from :func:`episode_row`) in one transaction; returns how many were new.

        A row whose key is already stored is skipped: episodes are deterministic, so a
        second computation of it is the same row. With ``release``, the claim of that
        owner holding the rows' first episode is dropped in the same transaction.
        """
        if not rows:
            return 0
        placeholders = ", ".join("?" for _ in _ROW_COLUMNS)
        extras = [
            (*(row[c] for c in _KEY_COLUMNS), measure, value)
            for row in rows
            for measure, value in row.get("extra", {}).items()
        ]
        before = self._db.total_changes
        with self._transaction() as db:
            db.executemany(
                f"INSERT INTO episodes ({', '.join(_ROW_COLUMNS)}) VALUES ({placeholders}) "
                f"ON CONFLICT DO NOTHING",
                [tuple(row[c] for c in _ROW_COLUMNS) for row in rows],
            )
            written = self._db.total_changes - before
            if extras:
                db.execute(_EXTRA_TABLE)
                db.executemany(
                    "INSERT INTO extra_measures VALUES (?, ?, ?, ?, ?, ?, ?) "
                    "ON CONFLICT DO NOTHING",
                    extras,
                )
            if release is not None:
                head = rows[0]
                db.execute(
                    f"DELETE FROM claims WHERE token = ? AND {_OVERLAPPING}",
                    (release.token, head["world"], head["config_hash"], head["agent"],
                     head["p"], head["episode"] + 1, head["episode"]),
                )
        return written

    # -- claims: sweeps sharing this file split its work ----------------------------

    def claim(
        self, world: str, config_hash: str, agent: str, p: str, first: int, stop: int,
        owner: ClaimOwner,
    ) -> set[int] | None:
        """Claim episodes ``first`` to ``stop - 1`` of (world, agent, p) for ``owner``.

        One transaction: claims over the range left by processes that are gone are taken
        over, and the claim is made unless a live claim of another sweep overlaps it.
        Returns the episodes of the range already stored (no claim is made when that is
        all of them), or None when another sweep holds part of the range.
        """
        key = (world, config_hash, agent, p, stop, first)
        now = time.time()
        if not self._claims_ready:
            with self._transaction() as db:
                db.execute(_CLAIMS_TABLE)
            self._claims_ready = True
        with self._transaction() as db:
            for token, host, pid, started, claimed_at in db.execute(
                f"SELECT token, host, pid, started, claimed_at FROM claims WHERE {_OVERLAPPING}",
                key,
            ).fetchall():
                if token != owner.token and _claim_is_live(host, pid, started, claimed_at, now):
                    return None
            stored = {
                episode
                for (episode,) in db.execute(
                    "SELECT episode FROM episodes WHERE world = ? AND agent = ? AND p = ? "
                    "AND episode >= ? AND episode < ? AND config_hash = ?",
                    (world, agent, p, first, stop, config_hash),
                )
            }
            db.execute(f"DELETE FROM claims WHERE {_OVERLAPPING}", key)
            if len(stored) < stop - first:
                db.execute(
                    "INSERT INTO claims (world, config_hash, agent, p, first, stop, token, "
                    "host, pid, started, claimed_at) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
                    (world, config_hash, agent, p, first, stop, owner.token, owner.host,
                     owner.pid, owner.started, now),
                )
        return stored

    def release_claims(self, owner: ClaimOwner) -> None:
        """Drop every claim of ``owner`` (a sweep that ends, finished or not)."""
        if not self._claims_ready:
            return  # this connection never claimed anything
        with self._transaction() as db:
            db.execute("DELETE FROM claims WHERE token = ?", (owner.token,))

    def count_stored(
        self, world: str, config_hash: str, agents: Sequence[str], ps: Sequence[str],
        episodes: int,
    ) -> int:
        """How many episodes of a grid's block of ``world`` are stored (for its progress)."""
        marks = ", ".join("?" for _ in agents), ", ".join("?" for _ in ps)
        return self._db.execute(
            f"SELECT COUNT(*) FROM episodes WHERE world = ? AND config_hash = ? AND agent IN "
            f"({marks[0]}) AND p IN ({marks[1]}) AND episode < ?",
            (world, config_hash, *agents, *ps, episodes),
        ).fetchone()[0]

    def count(self, world: str | None = None) -> int:
        """How many episodes are stored (in ``world``, if given)."""
        if world is None:
            return self._db.execute("SELECT COUNT(*) FROM episodes").fetchone()[0]
        return self._db.execute(
            "SELECT COUNT(*) FROM episodes WHERE world = ?", (world,)
        ).fetchone()[0]

    def rows(self, worlds: Iterable[str] | None = None) -> list[dict[str, Any]]:
        """Every stored row (of the given worlds) under each world's recorded configuration,
        in key order."""
        configs = self.world_configs()
        wanted = list(configs) if worlds is None else [w for w in worlds if w in configs]
        out: list[dict[str, Any]] = []
        for world in wanted:
            cursor = self._db.execute(
                f"SELECT {', '.join(_ROW_COLUMNS)} FROM episodes "
                f"WHERE world = ? AND config_hash = ? ORDER BY agent, CAST(p AS REAL), episode",
                (world, configs[world][0]),
            )
            found = [dict(zip(_ROW_COLUMNS, row, strict=True)) for row in cursor]
            self._add_extra_measures(world, configs[world][0], found)
            out.extend(found)
        return out

    def _add_extra_measures(self, world: str, config_hash: str, rows: list[dict[str, Any]]) -> None:
        """Put each row's measures from ``extra_measures`` (if the file has it) into the row."""
        has_table = self._db.execute(
            "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = 'extra_measures'"
        ).fetchone()
        if not has_table:
            return
        by_key = {(r["agent"], r["p"], r["episode"]): r for r in rows}
        for agent, p, episode, measure, value in self._db.execute(
            "SELECT agent, p, episode, measure, value FROM extra_measures "
            "WHERE world = ? AND config_hash = ?",
            (world, config_hash),
        ):
            row = by_key.get((agent, p, episode))
            if row is not None:
                row[measure] = value
