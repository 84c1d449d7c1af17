"""Replicate seed sets: the paper's grid run on R independent sets of maps, claims per set.

One set of 100 episodes per point moves the count of claims held by two either way, so a
claim is tested on each of R replicates, and the verdict is "holds in k of R". Replicate
``r`` is the grid with base seed ``base + r`` (``rhtn reproduce --seed`` gives ``base``,
0 by default, so replicate ``r`` uses base seed ``r``): every world seed differs between
replicates, and replicate 0 is the paper's own seed set, the one the figures show.

Replicate 0 lives in the results directory itself (so ``rhtn report DIR`` and every
other reader see it as before); replicate ``r >= 1`` in ``DIR/replicates/replicate-r``,
each a results directory of its own with its own store, so it resumes like any sweep.

The rule: a claim is **reproduced** when it holds in at least four fifths of the
replicates, rounded up (:func:`reproduced_at`: 4 of 5, 8 of 10, 3 of 3, 1 of 1).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rhtn.errors import ConfigError
from rhtn.lab.claims import CLAIMS, HOLDS, UNTESTED, Claim, Verdict
from rhtn.lab.grid import Grid

REPLICATES_DIR = "replicates"
"""The folder of a results directory that holds replicates 1 to R - 1."""
DEFAULT_REPLICATES = 5
"""``rhtn reproduce``'s default number of replicates."""


def reproduced_at(replicates: int) -> int:
    """The fewest replicates a claim must hold in to count as reproduced: ceil(4R / 5).

    >>> [reproduced_at(r) for r in (1, 2, 3, 5, 10)]
    [1, 2, 3, 4, 8]
    """
    return math.ceil(4 * replicates / 5)


def check_replicates(replicates: object) -> int:
    """``replicates`` if it is a whole number >= 1, else :class:`ConfigError`."""
    if type(replicates) is not int or replicates < 1:
        raise ConfigError(f"--replicates must be a whole number >= 1, not {replicates!r}")
    return replicates


def replicate_dir(out: str | Path, replicate: int) -> Path:
    """The results directory of replicate ``replicate`` of the results in ``out``."""
    out = Path(out)
    return out if replicate == 0 else out / REPLICATES_DIR / f"replicate-{replicate}"


def found_replicates(out: str | Path) -> int:
    """How many replicates ``out`` holds: 1 plus the consecutive replicate folders from 1."""
    count = 1
    while (replicate_dir(out, count) / "results.sqlite").is_file():
        count += 1
    return count


def run_replicates(
    grid: Callable[[int], Grid],
    out: str | Path,
    replicates: int,
    *,
    base_seed: int = 0,
    sweep: Callable[..., Any] | None = None,
    on_done: Callable[[int, Any], None] | None = None,
    **options: Any,
) -> list[Any]:
    """Sweep ``grid(base_seed + r)`` into :func:`replicate_dir` for r = 0 .. R - 1.

    ``options`` go to :func:`rhtn.lab.sweep.run_sweep` (backend, workers, overrides, ...);
    ``on_done(r, result)`` is called after each replicate. Returns the sweep results.
    """
    check_replicates(replicates)
    if sweep is None:
        from rhtn.lab.sweep import run_sweep

        sweep = run_sweep
    results = []
    for r in range(replicates):
        result = sweep(grid(base_seed + r), replicate_dir(out, r), **options)
        results.append(result)
        if on_done is not None:
            on_done(r, result)
    return results


@dataclass(frozen=True)
class Tally:
    """One claim over the replicates: its status on each, and what that makes it.

    Attributes:
        claim: the paper's claim.
        statuses: its status on replicate 0, 1, ... (holds, does not hold, not tested).
    """

    claim: Claim
    statuses: tuple[str, ...]

    @property
    def holds(self) -> int:
        """k: the replicates it holds in."""
        return sum(s == HOLDS for s in self.statuses)

    @property
    def replicates(self) -> int:
        """R: the replicates it was set against."""
        return len(self.statuses)

    @property
    def tested(self) -> bool:
        """False when no replicate could test it."""
        return any(s != UNTESTED for s in self.statuses)

    @property
    def reproduced(self) -> bool:
        """Holds in at least :func:`reproduced_at` of the replicates."""
        return self.holds >= reproduced_at(self.replicates)

    def text(self) -> str:
        """``"holds in 4 of 5"``."""
        return f"holds in {self.holds} of {self.replicates}"


def tally(per_replicate: Sequence[Sequence[Verdict]]) -> list[Tally]:
    """One :class:`Tally` per claim from each replicate's verdicts (all in one claim order)."""
    if not per_replicate:
        return []
    claims = [v.claim for v in per_replicate[0]]
    return [
        Tally(claim, tuple(verdicts[i].status for verdicts in per_replicate))
        for i, claim in enumerate(claims)
    ]


def replicate_verdicts(
    out: str | Path,
    replicates: int | None = None,
    claims: Sequence[Claim] = CLAIMS,
    worlds: Mapping[str, str] | None = None,
    first: int = 0,
) -> list[list[Verdict]]:
    """The verdicts of every claim on each replicate of ``out`` (default: all found),
    from replicate ``first`` on.

    ``worlds`` (world -> configuration hash) keeps only replicates made under those
    configurations: a replicate of another configuration is refused with the hashes.
    """
    from rhtn.lab.cells import load_cells
    from rhtn.lab.claims import check_claims
    from rhtn.lab.store import ResultsFileError

    count = found_replicates(out) if replicates is None else check_replicates(replicates)
    verdicts = []
    for r in range(first, count):
        cells, configs, _, _ = load_cells(replicate_dir(out, r))
        if worlds is not None:
            for world, config_hash in worlds.items():
                stored = configs.get(world, (None,))[0]
                if stored is not None and stored != config_hash:
                    raise ResultsFileError(
                        f"{replicate_dir(out, r)} holds {world} under configuration "
                        f"{stored}, replicate 0 under {config_hash}: the replicates of one "
                        f"report share one configuration (rerun rhtn reproduce, or move it)"
                    )
        verdicts.append(check_claims(cells, claims))
    return verdicts
