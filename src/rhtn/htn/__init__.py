"""The HTN model and the offline planner: domains, tasks, and the SHOP-style search."""

from rhtn.htn.directives import Directive
from rhtn.htn.domain import Domain, Method
from rhtn.htn.planner import Decomposition, TreeNode, decompose, find_plan, seek_first_action
from rhtn.htn.tasks import Task, check_task, format_task, is_task

__all__ = [
    "Decomposition",
    "Directive",
    "Domain",
    "Method",
    "Task",
    "TreeNode",
    "check_task",
    "decompose",
    "find_plan",
    "format_task",
    "is_task",
    "seek_first_action",
]
