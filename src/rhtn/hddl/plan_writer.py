"""Write a solved HDDL problem in the IPC 2020 plan format.

::

    ==>
    0 walk hq a
    1 walk a b
    root 2 3
    2 deliver p1 c -> m-deliver 4 1 ...
    <==

The primitive actions come first, numbered from 0 in the order they run; then ``root``
with the ids of the problem's top tasks; then one line per decomposition, ``id task args
-> method child-ids``, in the order of the tree (parents before children). The
compiler's synthetic tasks never appear: ``__top__``'s children are the roots,
``__goal__`` and the goal checkpoints are left out, and a binder task gives way to the
action it bound.
"""

from __future__ import annotations

from collections.abc import Iterator

from rhtn.hddl.checkpoints import CHECKPOINT_PREFIX
from rhtn.hddl.compiler import BINDER_PREFIX, GOAL, TOP
from rhtn.hddl.problem import Problem
from rhtn.htn.planner import Decomposition, TreeNode


def plan_text(problem: Problem, decomposition: Decomposition) -> str:
    """The plan and its decomposition tree in the IPC 2020 format, ending in a newline.

    The tree is walked with an explicit stack, not by recursion: a plan of thousands of
    nested decompositions (Towers, Blocksworld) is written under the default recursion
    limit.
    """
    actions: list[str] = []
    methods: list[str] = []
    next_id = len(decomposition.plan)
    roots: list[int] = []
    # A frame: the node (None for the forest of roots), its own id (None for a node that
    # stands for its children: the top task, a binder), the index of its line in
    # ``methods``, the ids its children stand for so far, and the children left to visit.
    stack: list[tuple[TreeNode | None, int | None, int, list[int], Iterator[TreeNode]]] = [
        (None, None, -1, roots, iter(decomposition.roots))
    ]
    while stack:
        node, own, index, ids, children = stack[-1]
        child = next(children, None)
        if child is None:
            stack.pop()
            if node is None:
                continue
            parent_ids = stack[-1][3]
            if own is None:
                parent_ids.extend(ids)
            else:
                line = f"{own} {problem.name_task(node.task)} -> {node.method}"
                methods[index] = " ".join((line, *map(str, ids)))
                parent_ids.append(own)
            continue
        if child.method is None:
            ids.append(len(actions))
            actions.append(f"{len(actions)} {problem.name_task(child.task)}")
            continue
        name = child.task[0]
        if name == GOAL or name.startswith(CHECKPOINT_PREFIX):
            continue
        if name == TOP or name.startswith(BINDER_PREFIX):
            stack.append((child, None, -1, [], iter(child.children)))
            continue
        # Ids are given in the order of the tree, parents before children; the line is
        # filled in once the children have theirs.
        methods.append("")
        stack.append((child, next_id, len(methods) - 1, [], iter(child.children)))
        next_id += 1
    lines = ["==>", *actions, " ".join(("root", *map(str, roots))), *methods, "<=="]
    return "\n".join(lines) + "\n"
