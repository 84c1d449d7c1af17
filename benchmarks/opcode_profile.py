"""A deterministic profile: the bytecodes each function executes over a slice of the paper's grid.

Time on a shared machine moves by tens of percent between runs, and cProfile's own
overhead distorts small functions; counting the opcodes each code object executes
(``sys.settrace`` with ``f_trace_opcodes``) gives the same figures every run. It shows
where the engine's per-decision work goes beside the direct loop's.

Run: ``.venv/bin/python benchmarks/opcode_profile.py engine oreschu compliant`` (or
``direct``, ``bound``); ``--episodes`` sets how many of the cell's episodes are counted
(every 8th of the grid's, as in BENCHMARKS.md). About a hundred times slower than the
episodes themselves.
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from collections.abc import Callable
from pathlib import Path
from types import CodeType, FrameType
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from direct_loop import direct_episode
from engine_bound import bound_episode
from rhtn import run_episode
from rhtn.lab.grid import paper_grid

EPISODE_FNS: dict[str, Callable[..., dict]] = {
    "engine": run_episode, "direct": direct_episode, "bound": bound_episode,
}


def count_opcodes(fn: Callable[..., dict], specs: list[Any]) -> Counter[CodeType]:
    """The opcodes each code object executes while ``fn`` plays every episode of ``specs``."""
    counts: Counter[CodeType] = Counter()

    def trace(frame: FrameType, event: str, arg: Any) -> Any:
        frame.f_trace_opcodes = True
        if event == "opcode":
            counts[frame.f_code] += 1
        return trace

    sys.settrace(trace)
    try:
        for s in specs:
            fn(s.world, s.agent, s.p_value, s.seed)
    finally:
        sys.settrace(None)
    return counts


def main() -> None:
    """Print the total and the functions that execute the most opcodes."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("variant", choices=sorted(EPISODE_FNS))
    parser.add_argument("world", choices=("oreschu", "monster"))
    parser.add_argument("agent", choices=("compliant", "nonadaptive", "adaptive"))
    parser.add_argument("--episodes", type=int, default=40, help="episodes counted")
    parser.add_argument("--top", type=int, default=15, help="functions listed")
    args = parser.parse_args()
    specs = [s for s in list(paper_grid().specs())[::8]
             if s.world == args.world and s.agent == args.agent][:args.episodes]
    fn = EPISODE_FNS[args.variant]
    for s in specs[:2]:  # warm: the first episodes build caches the rest reuse
        fn(s.world, s.agent, s.p_value, s.seed)
    counts = count_opcodes(fn, specs)
    print(f"{args.variant} {args.world} {args.agent}: {len(specs)} episodes, "
          f"{sum(counts.values()):,} opcodes")
    for code, n in counts.most_common(args.top):
        where = code.co_filename.split("/src/")[-1].split("/benchmarks/")[-1]
        print(f"{n:10,d}  {where}:{code.co_firstlineno} {code.co_name}")


if __name__ == "__main__":
    main()
