"""The summaries of a results directory: what the report, the figures and the replicates read.

One function, :func:`load_cells`, so that :mod:`rhtn.lab.report` and
:mod:`rhtn.lab.replicates` both read results the same way without importing each other.
"""

from __future__ import annotations

from pathlib import Path

from rhtn.lab.measures import measures_of
from rhtn.lab.stats import Cell, summarise
from rhtn.lab.store import ResultsStore
from rhtn.worlds.registry import PAPER_WORLDS


def load_cells(directory: str | Path) -> tuple[list[Cell], dict, dict[str, str], int]:
    """The summaries of a results directory, its world configurations, its metadata and
    its episode count.

    Raises:
        ResultsFileError: no usable results file in ``directory``.
    """
    with ResultsStore.open(directory) as store:
        rows = store.rows()
        configs = store.world_configs()
        meta = store.meta()
    cells = summarise(rows, measures_of)
    # The paper's worlds in the paper's order (O-RESCHU, then MONSTER), then any other.
    rank = {world: i for i, world in enumerate(PAPER_WORLDS)}
    cells.sort(key=lambda c: rank.get(c.world, len(rank)))
    ordered = dict(sorted(configs.items(), key=lambda item: rank.get(item[0], len(rank))))
    return cells, ordered, meta, len(rows)
