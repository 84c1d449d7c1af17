"""The lab: sweeps over the paper's grid, executors, the results store, statistics,
figures, the paper's claims and the report (paper Section 6).

The flow is ``grid`` (what to run, with which seeds) -> ``executors`` (run it: serially,
on a process pool or on Ray) -> ``store`` (one SQLite row per episode) -> ``stats``
(mean and 95% CI) -> ``figures`` / ``claims`` / ``report``. matplotlib and Ray are
imported only inside the functions that need them.
"""

from rhtn.lab.grid import (
    PAPER_EPISODES,
    PAPER_PROBABILITIES,
    EpisodeSpec,
    Grid,
    p_key,
    paper_grid,
    parse_agents,
    parse_probabilities,
    parse_worlds,
    world_seed,
)
from rhtn.lab.stats import Summary, mean_ci, t_quantile

__all__ = [
    "PAPER_EPISODES",
    "PAPER_PROBABILITIES",
    "EpisodeSpec",
    "Grid",
    "Summary",
    "mean_ci",
    "p_key",
    "paper_grid",
    "parse_agents",
    "parse_probabilities",
    "parse_worlds",
    "t_quantile",
    "world_seed",
]
