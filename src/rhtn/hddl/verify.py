"""Is a plan in the IPC 2020 format a solution of an HDDL problem? ``rhtn verify``'s checker.

The plan (read by :mod:`rhtn.hddl.plan_reader`) is checked against the parsed model
(:mod:`rhtn.hddl.model`) with the verifier's own evaluator (:mod:`rhtn.hddl.verify_eval`):
it shares no matching or compiled code with the planner, so a planner bug cannot hide
behind the same bug here. In this order, stopping at the first failure:

1. the tree: every id named on the ``root`` line or as a child is an action or a
   decomposed task, and none is named twice;
2. the root tasks are the problem's ``:htn`` tasks, in their order (its parameters bound
   consistently, of their types, its constraints true); a single root ``__top``
   decomposed by ``__top_method`` stands for them, as pandaPIparser allows; then every
   action and every decomposition line must belong to the tree;
3. walking the tree depth first, children in order, which runs the actions:

   - every decomposition is an instance of its method: the method decomposes that task,
     its subtasks in the method's order are the children (names and arguments), its
     parameters bound consistently and of their types, its ``:constraints`` and its
     precondition true in the state where its first primitive descendant runs (or, when
     it decomposes into nothing, in the state at its place in the plan), for some value
     of the parameters nothing else binds;
   - the tree's leaves are the plan's actions in the plan's order, and each action is
     applicable in turn (arguments of the parameters' types, precondition true), its
     effects applied deletes first;

4. the problem's goal holds in the final state.

A :class:`Verdict` says valid or not with one message naming the plan's line at fault.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from rhtn.errors import HDDLError
from rhtn.hddl.model import (
    And,
    DomainModel,
    Method,
    Parameter,
    ProblemModel,
    Subtask,
)
from rhtn.hddl.plan_reader import IPCPlan, PlanAction, PlanDecomposition, read_plan
from rhtn.hddl.reader import read_domain, read_problem
from rhtn.hddl.verify_eval import (
    Binding,
    Context,
    State,
    Universe,
    effect_changes,
    first_false,
    holds,
    render,
    type_text,
)

TOP_TASK = "__top"
TOP_METHOD = "__top_method"


@dataclass(frozen=True)
class Verdict:
    """The verifier's answer: valid or not, one message, the plan line at fault (if any)."""

    valid: bool
    message: str
    line: int | None = None


class _Invalid(Exception):
    """The first failure found: where in the plan and why (caught by :func:`verify`)."""

    def __init__(self, line: int | None, reason: str) -> None:
        super().__init__(reason)
        self.line = line
        self.reason = reason


def verify(domain: DomainModel, problem: ProblemModel, plan: IPCPlan) -> Verdict:
    """Check ``plan`` against the problem; the verdict names the first line at fault."""
    try:
        summary = _Checker(domain, problem, plan).run()
    except _Invalid as failure:
        return Verdict(False, f"{plan.where(failure.line)}: {failure.reason}", failure.line)
    return Verdict(True, f"{plan.source}: {summary}")


def verify_files(
    domain_path: str | Path, problem_path: str | Path, plan_path: str | Path
) -> Verdict:
    """Read the three files and check the plan.

    Bad input raises one error (the command line's exit status 2):
    :class:`~rhtn.errors.HDDLError` for a domain or problem that cannot be read,
    :class:`~rhtn.hddl.plan_reader.PlanFormatError` for a malformed plan.
    """
    domain = read_domain(_read_text(domain_path), filename=str(domain_path))
    problem = read_problem(_read_text(problem_path), domain, filename=str(problem_path))
    return verify(domain, problem, read_plan(plan_path))


def _read_text(path: str | Path) -> str:
    """The text of an HDDL file, or an :class:`HDDLError` saying why it cannot be read."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        reason = err.strerror if isinstance(err, OSError) and err.strerror else str(err)
        raise HDDLError(f"cannot read the file: {reason}", filename=str(path)) from err


def _node(plan_line: PlanAction | PlanDecomposition) -> str:
    """``id (task args)`` for a message."""
    return f"{plan_line.id} {plan_line.describe()}"


def _subtask(subtask: Subtask) -> str:
    """A method's or network's subtask as HDDL writes it."""
    return "(" + " ".join((subtask.name, *subtask.args)) + ")"


def _unify(terms: tuple[str, ...], values: tuple[str, ...], binding: Binding) -> str | None:
    """Bind ``terms``' variables to ``values`` in place; the clash, if any, as a reason."""
    for term, value in zip(terms, values, strict=True):
        if not term.startswith("?"):
            if term != value:
                return f"the constant {term} is given {value}"
        elif binding.setdefault(term, value) != value:
            return f"{term} is bound to {binding[term]} and to {value}"
    return None


class _Checker:
    """One verification: the model, the plan, and the state as the actions run."""

    def __init__(self, domain: DomainModel, problem: ProblemModel, plan: IPCPlan) -> None:
        self.domain = domain
        self.problem = problem
        self.plan = plan
        self.universe = Universe(problem.objects, domain.types)
        self.state = State((atom.predicate, atom.args) for atom in problem.init)
        self.actions = {action.id: action for action in plan.actions}
        self.decompositions = {line.id: line for line in plan.decompositions}
        self.methods: dict[str, Method] = {}
        for method in domain.methods:
            self.methods.setdefault(method.name, method)
        self.referrer: dict[int, int] = {}  # id -> the line naming it (root line or parent)
        self.position = 0  # how many of the plan's actions have run

    def run(self) -> str:
        """Every check in order; returns the summary of a valid plan, raises :class:`_Invalid`."""
        roots, root_line, top = self._roots()
        self._check_tree(roots, root_line, top)
        self._check_roots(roots, root_line)
        self._check_every_line_used()
        self._walk(roots)
        self._check_goal()
        goal = "" if self.problem.goal == And(()) else ", goal reached"
        actions, decompositions = len(self.plan.actions), len(self.plan.decompositions)
        return f"{actions} actions, {decompositions} decompositions{goal}"

    # -- 1. the tree -------------------------------------------------------------------

    def _roots(self) -> tuple[tuple[int, ...], int, PlanDecomposition | None]:
        """The root ids standing for the problem's tasks (through ``__top`` if given)."""
        plan = self.plan
        if len(plan.root) == 1:
            top = self.decompositions.get(plan.root[0])
            if top is not None and top.task == TOP_TASK:
                if top.method != TOP_METHOD or top.args:
                    raise _Invalid(
                        top.line,
                        f"the root task {TOP_TASK} takes no arguments "
                        f"and is decomposed by {TOP_METHOD}",
                    )
                return top.children, top.line, top
        return plan.root, plan.root_line, None

    def _check_tree(
        self, roots: tuple[int, ...], root_line: int, top: PlanDecomposition | None
    ) -> None:
        """Every id in the tree is an action or a decomposed task, and is named once."""
        if top is not None:
            self.referrer[top.id] = self.plan.root_line
        todo = [(ident, root_line) for ident in reversed(roots)]
        while todo:
            ident, line = todo.pop()
            if ident in self.referrer:
                raise _Invalid(
                    line,
                    f"id {ident} is used twice in the tree "
                    f"(already on line {self.referrer[ident]})",
                )
            self.referrer[ident] = line
            if ident in self.actions:
                continue
            decomposition = self.decompositions.get(ident)
            if decomposition is None:
                raise _Invalid(line, f"id {ident} is neither an action nor a decomposed task")
            todo.extend((child, decomposition.line) for child in reversed(decomposition.children))

    def _check_every_line_used(self) -> None:
        """Every action and every decomposition line belongs to the tree."""
        for action in self.plan.actions:
            if action.id not in self.referrer:
                raise _Invalid(
                    action.line,
                    f"action {_node(action)} is in no decomposition "
                    "(every action must be used exactly once)",
                )
        for decomposition in self.plan.decompositions:
            if decomposition.id not in self.referrer:
                raise _Invalid(
                    decomposition.line,
                    f"task {_node(decomposition)} is not reachable from the root",
                )

    # -- 2. the root -------------------------------------------------------------------

    def _check_roots(self, roots: tuple[int, ...], root_line: int) -> None:
        """The roots are the problem's :htn tasks in order, its parameters consistent."""
        htn = self.problem.htn
        tasks = htn.subtasks if htn is not None else ()
        wanted = " ".join(_subtask(task) for task in tasks) or "nothing"
        if len(roots) != len(tasks):
            raise _Invalid(
                root_line,
                f"the root has {len(roots)} tasks, the problem's :htn has {len(tasks)}: {wanted}",
            )
        if htn is None:
            return
        binding: Binding = {}
        for index, (ident, task) in enumerate(zip(roots, tasks, strict=True), start=1):
            node = self._line_of(ident)
            reason = None
            if (node.name if isinstance(node, PlanAction) else node.task) != task.name:
                reason = "another task"
            elif len(node.args) != len(task.args):
                reason = f"{len(node.args)} arguments, not {len(task.args)}"
            else:
                reason = _unify(task.args, node.args, binding)
            if reason is not None:
                raise _Invalid(
                    root_line,
                    f"root task {index}, {_node(node)} (line {node.line}), "
                    f"is not the problem's task {index}, "
                    f"{_subtask(task)}: {reason}",
                )
        self._check_types(htn.parameters, binding, root_line, "the problem's :htn")
        context = Context(self.state, self.universe, _types(htn.parameters))
        if not holds(htn.constraints, binding, context):
            failed = first_false(htn.constraints, binding, context) or htn.constraints
            raise _Invalid(
                root_line, f"the problem's :htn constraint {render(failed, binding)} is false"
            )

    # -- 3. the walk -------------------------------------------------------------------

    def _walk(self, roots: tuple[int, ...]) -> None:
        """Depth first through the tree: each decomposition checked, each action run."""
        todo = list(reversed(roots))
        while todo:
            ident = todo.pop()
            action = self.actions.get(ident)
            if action is not None:
                self._run(action)
                continue
            decomposition = self.decompositions[ident]
            self._check_decomposition(decomposition)
            todo.extend(reversed(decomposition.children))

    def _run(self, action: PlanAction) -> None:
        """The tree's next leaf is the plan's next action, applicable now; apply it."""
        expected = self.plan.actions[self.position]
        if expected.id != action.id:
            raise _Invalid(
                expected.line,
                f"the plan runs action {_node(expected)} here, but "
                f"the tree's next action is {_node(action)} (line "
                f"{action.line}, a child on line "
                f"{self.referrer[action.id]})",
            )
        schema = self.domain.actions.get(action.name)
        if schema is None:
            known = (
                "a compound task, not an action"
                if action.name in self.domain.tasks
                else ("not an action of the domain")
            )
            raise _Invalid(action.line, f"{action.name} is {known}")
        if len(action.args) != len(schema.parameters):
            raise _Invalid(
                action.line,
                f"{action.name} takes {len(schema.parameters)} arguments, got {len(action.args)}",
            )
        binding = {
            param.name: value for param, value in zip(schema.parameters, action.args, strict=True)
        }
        self._check_types(schema.parameters, binding, action.line, f"action {action.name}")
        context = Context(self.state, self.universe, _types(schema.parameters))
        failed = first_false(schema.precondition, binding, context)
        if failed is not None:
            raise _Invalid(
                action.line,
                f"action {_node(action)} is not applicable: {render(failed, binding)} is false",
            )
        deletes, adds = effect_changes(schema.effects, binding)
        self.state.apply(deletes, adds)
        self.position += 1

    def _check_decomposition(self, line: PlanDecomposition) -> None:
        """``line`` is an instance of its method, applicable in the current state."""
        method = self.methods.get(line.method)
        if line.task in self.domain.actions:
            raise _Invalid(
                line.line, f"{line.task} is an action: only compound tasks are decomposed"
            )
        if method is None:
            raise _Invalid(line.line, f"the domain has no method {line.method}")
        if method.task.name != line.task:
            raise _Invalid(
                line.line, f"method {method.name} decomposes {method.task.name}, not {line.task}"
            )
        if len(line.args) != len(method.task.args):
            raise _Invalid(
                line.line,
                f"{line.task} takes {len(method.task.args)} arguments, got {len(line.args)}",
            )
        binding: Binding = {}
        clash = _unify(method.task.args, line.args, binding)
        if clash is not None:
            raise _Invalid(
                line.line, f"method {method.name} is for {_subtask(method.task)}: {clash}"
            )
        subtasks = method.subtasks
        if len(line.children) != len(subtasks):
            listed = " ".join(_subtask(subtask) for subtask in subtasks) or "nothing"
            raise _Invalid(
                line.line,
                f"method {method.name} has {len(subtasks)} subtasks "
                f"({listed}), the line gives {len(line.children)}",
            )
        for index, (child, subtask) in enumerate(zip(line.children, subtasks, strict=True), 1):
            self._check_child(line, method, index, self._line_of(child), subtask, binding)
        self._check_types(method.parameters, binding, line.line, f"method {method.name}")
        context = Context(self.state, self.universe, _types(method.parameters))
        if not holds(And((method.constraints, method.precondition)), binding, context):
            raise _Invalid(line.line, self._why_not_applicable(method, binding, context))

    def _check_child(
        self,
        line: PlanDecomposition,
        method: Method,
        index: int,
        child: PlanAction | PlanDecomposition,
        subtask: Subtask,
        binding: Binding,
    ) -> None:
        """Child ``index`` of ``line`` is the method's subtask ``index``, consistently bound."""
        is_action = isinstance(child, PlanAction)
        name = child.name if isinstance(child, PlanAction) else child.task
        reason = None
        if name != subtask.name:
            reason = "another task"
        elif is_action != (subtask.name in self.domain.actions):
            reason = "an action" if is_action else "a decomposed task, not an action"
        elif len(child.args) != len(subtask.args):
            reason = f"{len(child.args)} arguments, not {len(subtask.args)}"
        else:
            reason = _unify(subtask.args, child.args, binding)
        if reason is not None:
            raise _Invalid(
                line.line,
                f"child {index}, {_node(child)} (line {child.line}), is "
                f"not subtask {index} of method {method.name}, "
                f"{_subtask(subtask)}: {reason}",
            )

    def _why_not_applicable(self, method: Method, binding: Binding, context: Context) -> str:
        """The message for a method whose constraints or precondition fail."""
        at = self._here()
        open_variables = [p.name for p in method.parameters if p.name not in binding]
        some = f" for any value of {', '.join(open_variables)}" if open_variables else ""
        if not holds(method.constraints, binding, context):
            what, formula = "constraints", method.constraints
        else:
            what, formula = "precondition", method.precondition
        if open_variables:
            return f"method {method.name}'s {what} {render(formula, binding)} is false {at}{some}"
        failed = first_false(formula, binding, context) or formula
        return f"method {method.name}'s {what} is false {at}: {render(failed, binding)}"

    def _here(self) -> str:
        """Where the walk is, for messages: before which action, or after the last."""
        if self.position < len(self.plan.actions):
            action = self.plan.actions[self.position]
            return f"before action {action.id} (line {action.line})"
        return "after the last action"

    # -- 4. the goal -------------------------------------------------------------------

    def _check_goal(self) -> None:
        """The problem's goal holds once every action has run."""
        context = Context(self.state, self.universe, {})
        failed = first_false(self.problem.goal, {}, context)
        if failed is not None:
            raise _Invalid(
                None, f"the problem's goal is false after the last action: {render(failed)}"
            )

    # -- helpers -----------------------------------------------------------------------

    def _line_of(self, ident: int) -> PlanAction | PlanDecomposition:
        """The action or decomposition line of ``ident`` (the tree check made sure it exists)."""
        action = self.actions.get(ident)
        return action if action is not None else self.decompositions[ident]

    def _check_types(
        self, parameters: tuple[Parameter, ...], binding: Binding, line: int, owner: str
    ) -> None:
        """Every bound parameter is an object of the parameter's type."""
        for parameter in parameters:
            value = binding.get(parameter.name)
            if value is None or self.universe.has_type(value, parameter.types):
                continue
            wanted = type_text(parameter.types)
            if value not in self.universe.objects:
                raise _Invalid(
                    line,
                    f"{owner}: {parameter.name} - {wanted} is {value}, "
                    "which is no object of the problem",
                )
            raise _Invalid(
                line,
                f"{owner}: {parameter.name} - {wanted} is {value}, a "
                f"{self.universe.objects[value]}, not a {wanted}",
            )


def _types(parameters: tuple[Parameter, ...]) -> dict[str, tuple[str, ...]]:
    """Each parameter's type, by variable."""
    return {parameter.name: parameter.types for parameter in parameters}
