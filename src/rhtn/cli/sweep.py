"""``rhtn sweep``: run every (world, agent, p, episode) of a grid into a results directory."""

from __future__ import annotations

import argparse
import os
from typing import Any

from rhtn.cli.options import add_beyond_paper_options, beyond_paper_options
from rhtn.errors import ConfigError
from rhtn.lab.executors import BACKENDS

HELP = "Run a grid of episodes (worlds x agents x p x episodes) into DIR/results.sqlite."


def add_backend_arguments(parser: argparse.ArgumentParser) -> None:
    """The options shared by ``sweep`` and ``reproduce``: where and how to run."""
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help=f"worker processes or local Ray CPUs (default: the number of CPUs, {os.cpu_count()})",
    )
    parser.add_argument(
        "--backend",
        choices=BACKENDS,
        default="process",
        help="serial, a local process pool (default), or Ray",
    )
    parser.add_argument(
        "--ray-address",
        default=None,
        metavar="ADDR",
        help="the Ray cluster to use with --backend ray (default: start a local Ray)",
    )
    parser.add_argument(
        "--seed", type=int, default=0, help="base seed of the world seeds (default 0)"
    )
    parser.add_argument(
        "--chunk",
        type=int,
        default=None,
        metavar="N",
        help="most episodes per task and per stored transaction (default: automatic, <= 200)",
    )


def backend_options(args: argparse.Namespace) -> dict[str, Any]:
    """The options of :func:`add_backend_arguments` that say where and how to run, as the
    keywords :func:`rhtn.lab.sweep.run_sweep` and the runs built on it take."""
    return {"backend": args.backend, "workers": args.workers,
            "ray_address": args.ray_address, "chunk": args.chunk}


def add_set_argument(parser: argparse.ArgumentParser) -> None:
    """``--set KEY=VALUE``, repeatable: a world setting, e.g. a reading of docs/worlds.md."""
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="change a world setting in every world that has it, e.g. --set "
        "step_order=vertical or --set abandon_covered_goal=false (repeatable; the "
        "readings of docs/worlds.md and their values: rhtn ablate --list); it changes the "
        "configuration hash, so use a fresh --out directory",
    )


def set_overrides(worlds: tuple[str, ...], items: list[str]) -> dict[str, dict[str, object]]:
    """Per world, the settings of ``--set`` items that world has (each read as its type).

    An item no world of the run has is refused, naming the worlds; so is ``p`` (swept).
    """
    from rhtn.worlds.registry import WORLDS, settings_from_text

    out: dict[str, dict[str, object]] = {world: {} for world in worlds}
    for item in items:
        key, sep, _ = item.partition("=")
        key = key.strip()
        if key == "p":
            raise ConfigError("--set p=...: p is swept, give it with --p")
        targets = [w for w in worlds if key in WORLDS.named(w).config.field_names()]
        if not sep or not key or not targets:
            if sep and key:
                raise ConfigError(
                    f"--set {item!r}: no world of this run ({', '.join(worlds)}) has a "
                    f"setting {key!r}"
                )
            settings_from_text(worlds[0], [item])  # raises the key=value message
        for world in targets:
            out[world].update(settings_from_text(world, [item]))
    return out


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``rhtn sweep``: the worlds and variants named are the registries'."""
    from rhtn.worlds.registry import WORLDS
    from rhtn.worlds.variants import PAPER_VARIANTS, VARIANTS

    parser.add_argument(
        "--world",
        default="all",
        help=f"{', '.join(WORLDS)}, a comma-separated list, or all (default); or hddl "
        f"alone, an HDDL problem with directives and events: --set domain=FILE --set "
        f"problem=FILE [--set directives=FILE] [--set events=FILE] [--set max_ticks=N], "
        f"p being the probability of the events file's (each-tick P (pred ...)) events "
        f"that make a fact true (docs/hddl-sweep.md)",
    )
    parser.add_argument(
        "--agents",
        default=",".join(PAPER_VARIANTS),
        help=f"comma-separated agent variants: {', '.join(VARIANTS)} (default: the paper's "
        f"three)",
    )
    add_beyond_paper_options(parser)
    add_set_argument(parser)
    parser.add_argument(
        "--p",
        default="0:0.5:0.05",
        metavar="P",
        help="respawn probabilities: start:stop:step, both ends included, or a "
        "comma-separated list (default 0:0.5:0.05)",
    )
    parser.add_argument(
        "--episodes", type=int, default=100, metavar="N",
        help="episodes per agent and p (default 100)",
    )
    parser.add_argument(
        "--out", default="results", metavar="DIR", help="results directory (default results)"
    )
    add_backend_arguments(parser)


def describe(result: object) -> str:
    """One line on what a sweep did."""
    from rhtn.lab.sweep import SweepResult

    assert isinstance(result, SweepResult)
    rate = (
        f", {result.ran / result.seconds:.0f} episodes/s" if result.ran and result.seconds else ""
    )
    others = f", {result.by_others} by other sweeps sharing it" if result.by_others else ""
    return (
        f"{result.total} episodes in {result.path}: {result.ran} run now, "
        f"{result.already_stored} already stored{others} ({result.seconds:.1f} s{rate})"
    )


def main(args: argparse.Namespace) -> int:
    """Run the sweep; returns 0."""
    from rhtn.lab.grid import Grid, parse_agents, parse_probabilities, parse_worlds
    from rhtn.lab.hddl_world import HDDL_WORLD
    from rhtn.lab.sweep import run_sweep

    if HDDL_WORLD in (name.strip().lower() for name in args.world.split(",")):
        return _main_hddl(args)
    grid = Grid(
        worlds=parse_worlds(args.world),
        agents=parse_agents(args.agents),
        probabilities=parse_probabilities(args.p),
        episodes=args.episodes,
        base_seed=args.seed,
    )
    sets = set_overrides(grid.worlds, args.set)
    result = run_sweep(
        grid,
        args.out,
        **backend_options(args),
        overrides={world: {**beyond_paper_options(world, args, sets[world]), **sets[world]}
                   for world in grid.worlds},
    )
    print(describe(result))
    return 0


def _main_hddl(args: argparse.Namespace) -> int:
    """``rhtn sweep --world hddl``: the sweep of one HDDL problem (:mod:`rhtn.lab.hddl_world`)."""
    from rhtn.lab.grid import Grid, parse_agents, parse_probabilities
    from rhtn.lab.hddl_world import AGENTS, HDDL_WORLD, parse_settings, run_hddl_episode
    from rhtn.lab.sweep import run_sweep

    if args.world.strip().lower() != HDDL_WORLD:
        raise ConfigError(f"--world {args.world}: hddl is swept alone (its --set settings "
                          f"name its files); sweep the other worlds in another run")
    for flag, given in (("--wind", args.wind is not None), ("--gap", args.gap is not None),
                        ("--energy-directive", args.energy_directive)):
        if given:
            raise ConfigError(f"{flag} is a grid worlds' option, not the hddl world's")
    items = list(args.set)
    if args.lookahead != 1:
        if any(item.partition("=")[0].strip() == "lookahead" for item in items):
            raise ConfigError("give the lookahead once: --lookahead or --set lookahead=N")
        items.append(f"lookahead={args.lookahead}")
    agents = parse_agents(args.agents)
    others = [agent for agent in agents if agent not in AGENTS]
    if others:
        raise ConfigError(f"--agents: the hddl world runs {', '.join(AGENTS)}, not "
                          f"{', '.join(others)}")
    grid = Grid(
        worlds=(HDDL_WORLD,),
        agents=agents,
        probabilities=parse_probabilities(args.p),
        episodes=args.episodes,
        base_seed=args.seed,
    )
    result = run_sweep(
        grid,
        args.out,
        **backend_options(args),
        episode_fn=run_hddl_episode,
        overrides={HDDL_WORLD: parse_settings(items)},
    )
    print(describe(result))
    return 0
