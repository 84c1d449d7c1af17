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
``__goal__`` is left out, and a binder task gives way to the action it bound.
"""

from __future__ import annotations

from rhtn.hddl.compiler import BINDER_PREFIX, GOAL, TOP
from rhtn.hddl.problem import Problem
from rhtn.htn.planner import Decomposition, TreeNode


def plan_text(problem: Problem, decomposition: Decomposition) -> str:
    """The plan and its decomposition tree in the IPC 2020 format, ending in a newline."""
    actions: list[str] = []
    methods: list[str] = []
    next_id = len(decomposition.plan)

    def refs(node: TreeNode) -> list[int]:
        """The ids ``node`` stands for in its parent's child list (writing its lines)."""
        nonlocal next_id
        if node.method is None:
            actions.append(f"{len(actions)} {problem.name_task(node.task)}")
            return [len(actions) - 1]
        name = node.task[0]
        if name == GOAL:
            return []
        if name == TOP or name.startswith(BINDER_PREFIX):
            return [i for child in node.children for i in refs(child)]
        own = next_id
        next_id += 1
        index = len(methods)
        methods.append("")  # the line is filled in once the children have their ids
        children = [i for child in node.children for i in refs(child)]
        line = f"{own} {problem.name_task(node.task)} -> {node.method}"
        methods[index] = " ".join((line, *map(str, children)))
        return [own]

    roots = [i for root in decomposition.roots for i in refs(root)]
    lines = ["==>", *actions, " ".join(("root", *map(str, roots))), *methods, "<=="]
    return "\n".join(lines) + "\n"
