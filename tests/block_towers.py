"""Random blocks-world towers for the GTPyhop tests: the same draw wherever it is used."""

from __future__ import annotations

import random
from typing import Any


def random_towers(blocks: list[int], rng: random.Random) -> dict[int, Any]:
    """Each block's support (``"table"`` or the block under it) in a random set of towers."""
    stacks: list[list[int]] = []
    for block in rng.sample(blocks, len(blocks)):
        if not stacks or rng.random() < 0.3:
            stacks.append([block])
        else:
            rng.choice(stacks).append(block)
    return {block: "table" if i == 0 else stack[i - 1]
            for stack in stacks for i, block in enumerate(stack)}
