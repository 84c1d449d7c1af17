"""The HDDL reader: a recursive-descent parser from text to :mod:`rhtn.hddl.model`.

:func:`read_domain` and :func:`read_problem` parse one file each, then check what a
parser alone cannot: every predicate, type, constant, object and task used is declared,
every use has the declared number of arguments, and every variable is bound (by the
construct's parameters or a quantifier). Anything wrong raises one
:class:`~rhtn.errors.HDDLError` naming the file, the line (and column, for syntax) and
what was expected or what is wrong.

Supported: ``:typing`` with type hierarchies and ``either``, constants, negative
preconditions, equality, ``and``/``or``/``not``/``imply``/``forall``/``exists`` in
preconditions, constraints and goals, method preconditions and ``:constraints``,
``:ordered-subtasks``/``:ordered-tasks``, ``:subtasks``/``:tasks`` with ``:ordering``
(pairs ``(< a b)`` that must fix one total order), a problem's ``:htn`` with
``:parameters``, and its ``:goal``. Refused with a message: a partial order, conditional
(``when``) effects, ``forall`` effects, numeric fluents (``:functions``,
``increase`` ...).
"""

from __future__ import annotations

from collections.abc import Iterable

from rhtn.errors import HDDLError
from rhtn.hddl.model import (
    ROOT_TYPE,
    TRUE,
    Action,
    And,
    Atom,
    DomainModel,
    Equal,
    Exists,
    Forall,
    Formula,
    Imply,
    Literal,
    Method,
    Not,
    Or,
    Parameter,
    Predicate,
    ProblemModel,
    Subtask,
    TaskNetwork,
    TaskSchema,
    is_variable,
)
from rhtn.hddl.tokens import Tokens

_NUMERIC = {"increase", "decrease", "assign", "scale-up", "scale-down", "<=", ">=", ">"}
_SUBTASK_KEYS = {":subtasks", ":tasks", ":ordered-subtasks", ":ordered-tasks"}


def read_domain(text: str, filename: str = "<domain>") -> DomainModel:
    """Parse and check an HDDL domain; raises :class:`HDDLError` on bad input."""
    tokens = Tokens(text, filename)
    reader = _DomainReader(tokens)
    model = reader.read()
    _DomainChecker(model).check()
    return model


def read_problem(text: str, domain: DomainModel, filename: str = "<problem>") -> ProblemModel:
    """Parse an HDDL problem of ``domain`` and check it; raises :class:`HDDLError`."""
    tokens = Tokens(text, filename)
    model = _ProblemReader(tokens, domain).read()
    _ProblemChecker(domain, model).check()
    return model


# -- parsing pieces shared by domains and problems -------------------------------------


class _Reader:
    """Recursive descent over :class:`Tokens`: the pieces both kinds of file share."""

    def __init__(self, tokens: Tokens) -> None:
        self.t = tokens

    def typed_list(self, variables: bool, what: str) -> list[tuple[str, tuple[str, ...], int]]:
        """``a b - t c - (either u v) d`` up to ``)``: (name, types, line) each.

        Untyped names are of type ``object``. Leaves the closing ``)`` in place.
        """
        t = self.t
        out: list[tuple[str, tuple[str, ...], int]] = []
        pending: list[tuple[str, int]] = []
        while t.peek() != ")":
            if t.peek() == "-":
                t.take()
                types = self.type_spec()
                if not pending:
                    raise t.error(what, t.pos - 1)
                out.extend((name, types, line) for name, line in pending)
                pending = []
                continue
            line = t.line()
            name = t.variable() if variables else t.name(what)
            pending.append((name, line))
        out.extend((name, (ROOT_TYPE,), line) for name, line in pending)
        return out

    def type_spec(self) -> tuple[str, ...]:
        """A type name or ``(either a b ...)``."""
        t = self.t
        if t.peek() == "(":
            t.take()
            t.expect("either", "'either' (a type union)")
            names = []
            while t.peek() != ")":
                names.append(t.name("a type name"))
            t.take()
            if not names:
                raise t.error("a type name", t.pos - 1)
            return tuple(dict.fromkeys(names))
        return (t.name("a type name"),)

    def parameters(self) -> tuple[Parameter, ...]:
        """``(?x ?y - t ...)``."""
        t = self.t
        t.expect("(", "'(' opening a parameter list")
        seen: set[str] = set()
        params = []
        start = t.pos
        for name, types, _ in self.typed_list(True, "a variable (?name)"):
            if name in seen:
                raise t.fail(f"parameter {name} is declared twice", start)
            seen.add(name)
            params.append(Parameter(name, types))
        t.take()
        return tuple(params)

    def term(self) -> str:
        """A variable or an object/constant name."""
        t = self.t
        word = t.peek()
        if word.startswith("?"):
            return t.variable()
        return t.name("a variable or an object name")

    def atom_body(self, predicate: str, line: int) -> Atom:
        """The arguments of an atom after its predicate, and its ``)``."""
        t = self.t
        words = t.words
        pos = t.pos
        start = pos
        # The hot loop of big problems (their :init): read plain words straight off the list.
        try:
            while words[pos] != ")":
                word = words[pos]
                if word == "(" or word[0] == ":" or word == "?":
                    t.pos = pos
                    raise t.error("a variable or an object name")
                pos += 1
        except IndexError:
            t.pos = pos
            raise t.error("')'") from None
        t.pos = pos + 1
        return Atom(predicate, tuple(words[start:pos]), line)

    def formula(self) -> Formula:
        """A precondition / constraint / goal formula; ``()`` is TRUE."""
        t = self.t
        t.expect("(", "'(' opening a formula")
        head = t.peek()
        if head == ")":
            t.take()
            return TRUE
        line = t.line()
        index = t.pos
        head = t.take()
        if head == "and" or head == "or":
            parts = []
            while t.peek() != ")":
                parts.append(self.formula())
            t.take()
            return And(tuple(parts)) if head == "and" else Or(tuple(parts))
        if head == "not":
            inner = self.formula()
            t.expect(")", "')' closing (not ...)")
            return Not(inner)
        if head == "imply":
            condition = self.formula()
            consequence = self.formula()
            t.expect(")", "')' closing (imply ...)")
            return Imply(condition, consequence)
        if head == "forall" or head == "exists":
            variables = self.parameters()
            body = self.formula()
            t.expect(")", f"')' closing ({head} ...)")
            return Forall(variables, body) if head == "forall" else Exists(variables, body)
        if head == "=":
            left = self.term()
            right = self.term()
            t.expect(")", "')' closing (= a b)")
            return Equal(left, right)
        if head in _NUMERIC or head == "<":
            raise t.fail(f"numeric conditions ({head} ...) are not supported", index)
        if head in "()" or head[0] in ":?":
            raise t.error("a predicate or a connective (and, or, not, imply, forall, exists, =)",
                          index)
        return self.atom_body(head, line)

    def effect(self) -> tuple[Literal, ...]:
        """An effect: ``()``, a literal, or ``(and literal ...)``."""
        literals: list[Literal] = []
        self._effect_into(literals)
        return tuple(literals)

    def _effect_into(self, out: list[Literal]) -> None:
        t = self.t
        t.expect("(", "'(' opening an effect")
        if t.peek() == ")":
            t.take()
            return
        index = t.pos
        line = t.line()
        head = t.take()
        if head == "and":
            while t.peek() != ")":
                self._effect_into(out)
            t.take()
            return
        if head == "not":
            t.expect("(", "'(' opening the atom of (not ...)")
            atom_line = t.line()
            atom_index = t.pos
            predicate = t.take()
            if predicate in ("and", "not", "when", "forall", "="):
                raise t.error("an atom inside (not ...) of an effect", atom_index)
            out.append(Literal(self.atom_body(predicate, atom_line), False))
            t.expect(")", "')' closing (not ...)")
            return
        if head == "when":
            raise t.fail("conditional effects (when ...) are not supported", index)
        if head == "forall":
            raise t.fail("universal effects (forall ...) are not supported", index)
        if head in _NUMERIC:
            raise t.fail(f"numeric effects ({head} ...) are not supported", index)
        if head in "()" or head[0] in ":?=":
            raise t.error("an atom, (not atom) or (and ...) in an effect", index)
        out.append(Literal(self.atom_body(head, line), True))

    def task_call(self, id_: str | None) -> Subtask:
        """``(name term ...)``, from its ``(``; ``id_`` is the subtask id read before it."""
        t = self.t
        t.expect("(", "'(' opening a task")
        line = t.line()
        name = t.name("a task name")
        args = []
        while t.peek() != ")":
            args.append(self.term())
        t.take()
        return Subtask(id_, name, tuple(args), line)

    def subtasks(self) -> list[Subtask]:
        """``()``, one subtask, or ``(and subtask ...)``; a subtask may carry an id."""
        t = self.t
        if t.peek() != "(":
            raise t.error("'(' opening the subtasks")
        if t.peek_at(1) == ")":
            t.pos += 2
            return []
        if t.peek_at(1) == "and":
            t.pos += 2
            out = []
            while t.peek() != ")":
                out.append(self.one_subtask())
            t.take()
            return out
        return [self.one_subtask()]

    def one_subtask(self) -> Subtask:
        """``(id (name term ...))`` or ``(name term ...)``."""
        t = self.t
        if t.peek() == "(" and t.peek_at(2) == "(":
            t.take()
            id_ = t.name("a subtask id")
            sub = self.task_call(id_)
            t.expect(")", "')' closing the subtask")
            return sub
        return self.task_call(None)

    def ordering(self) -> list[tuple[str, str, int]]:
        """``()``, ``(< a b)`` or ``(and (< a b) ...)``: (before, after, token index) pairs."""
        t = self.t
        t.expect("(", "'(' opening the ordering")
        if t.peek() == ")":
            t.take()
            return []
        if t.peek() == "and":
            t.take()
            pairs = []
            while t.peek() != ")":
                t.expect("(", "'(' opening an ordering pair (< a b)")
                pairs.append(self._pair())
            t.take()
            return pairs
        return [self._pair()]

    def _pair(self) -> tuple[str, str, int]:
        t = self.t
        index = t.pos
        op = t.take()
        if op not in ("<", ">"):
            raise t.error("'<' (an ordering pair (< a b))", index)
        first = t.name("a subtask id")
        second = t.name("a subtask id")
        t.expect(")", "')' closing the ordering pair")
        return (first, second, index) if op == "<" else (second, first, index)

    def total_order(
        self, subtasks: list[Subtask], pairs: list[tuple[str, str, int]], ordered: bool,
        what: str, index: int,
    ) -> list[Subtask]:
        """The subtasks in the one total order ``pairs`` fixes; refuses a partial order."""
        t = self.t
        if ordered:
            if pairs:
                raise t.fail(f"{what} has :ordered-subtasks and an :ordering", pairs[0][2])
            return subtasks
        if len(subtasks) <= 1:
            return subtasks
        ids: dict[str, int] = {}
        for i, sub in enumerate(subtasks):
            if sub.id is None:
                raise t.fail(f"{what}: its unordered subtasks need ids for :ordering", index)
            if sub.id in ids:
                raise t.fail(f"{what}: subtask id {sub.id!r} is used twice", index)
            ids[sub.id] = i
        after: list[set[int]] = [set() for _ in subtasks]
        before_count = [0] * len(subtasks)
        for first, second, where in pairs:
            for sid in (first, second):
                if sid not in ids:
                    raise t.fail(f"{what}: the ordering names {sid!r}, which is not one of "
                                 f"its subtask ids", where)
            a, b = ids[first], ids[second]
            if b not in after[a]:
                after[a].add(b)
                before_count[b] += 1
        order: list[int] = []
        ready = [i for i, n in enumerate(before_count) if n == 0]
        while ready:
            if len(ready) > 1:
                names = " and ".join(repr(subtasks[i].id) for i in ready[:2])
                raise t.fail(f"{what}: its :ordering is a partial order ({names} are not "
                             f"ordered); only totally ordered HDDL is supported", index)
            i = ready.pop()
            order.append(i)
            for j in sorted(after[i]):
                before_count[j] -= 1
                if before_count[j] == 0:
                    ready.append(j)
        if len(order) < len(subtasks):
            raise t.fail(f"{what}: its :ordering has a cycle", index)
        return [subtasks[i] for i in order]

    def read_network_keys(
        self, what: str, index: int, known: dict[str, object]
    ) -> tuple[list[Subtask], Formula]:
        """Read ``:key value`` pairs up to ``)``: the task-network keys, and ``known`` ones.

        ``known`` maps other accepted keys to a callable reading their value; it is filled
        with the values read. Returns the ordered subtasks and the constraints.
        """
        t = self.t
        subtasks: list[Subtask] = []
        ordered = True
        pairs: list[tuple[str, str, int]] = []
        constraints: Formula = TRUE
        seen: set[str] = set()
        readers = dict(known)
        known.clear()
        while t.peek() != ")":
            key_index = t.pos
            key = t.take()
            if key in seen:
                raise t.fail(f"{what}: {key} is given twice", key_index)
            seen.add(key)
            if key in _SUBTASK_KEYS:
                if seen & _SUBTASK_KEYS - {key}:
                    raise t.fail(f"{what}: two lists of subtasks", key_index)
                ordered = key.startswith(":ordered")
                subtasks = self.subtasks()
            elif key == ":ordering":
                pairs = self.ordering()
            elif key == ":constraints":
                constraints = self.formula()
            elif key in readers:
                known[key] = readers[key]()  # type: ignore[operator]
            else:
                accepted = sorted({*readers, *_SUBTASK_KEYS, ":ordering", ":constraints"})
                raise t.error(f"one of {', '.join(accepted)} in {what}", key_index)
        t.take()
        return self.total_order(subtasks, pairs, ordered, what, index), constraints


# -- domains -----------------------------------------------------------------------------


class _DomainReader(_Reader):
    def read(self) -> DomainModel:
        t = self.t
        t.expect("(", "'(define'")
        t.expect("define", "'define'")
        t.expect("(", "'(domain NAME)'")
        t.expect("domain", "'domain'")
        name = t.name("the domain's name")
        t.expect(")")
        self.requirements: list[str] = []
        self.types: dict[str, tuple[str, ...]] = {}
        self.type_lines: dict[str, int] = {}
        self.constants: dict[str, str] = {}
        self.predicates: dict[str, Predicate] = {}
        self.tasks: dict[str, TaskSchema] = {}
        self.actions: dict[str, Action] = {}
        self.methods: list[Method] = []
        while t.peek() == "(":
            t.take()
            index = t.pos
            section = t.take()
            if section == ":requirements":
                while t.peek() != ")":
                    self.requirements.append(t.take())
                t.take()
            elif section == ":types":
                self._types()
            elif section == ":constants":
                for obj, types, line in self.typed_list(False, "a constant's name"):
                    type_name = self._one_type(types, f"constant {obj!r}", line)
                    if type_name != ROOT_TYPE and type_name not in self.types:
                        raise HDDLError(f"constant {obj!r} has the undeclared type "
                                        f"{type_name!r}", t.filename, line)
                    self.constants[obj] = type_name
                t.take()
            elif section == ":predicates":
                self._predicates()
            elif section == ":task":
                self._task(index)
            elif section == ":action":
                self._action(index)
            elif section == ":method":
                self._method(index)
            elif section == ":functions":
                raise t.fail("numeric fluents (:functions) are not supported", index)
            else:
                raise t.error("a domain section (:requirements, :types, :constants, "
                              ":predicates, :task, :action, :method)", index)
        t.expect(")", "'(' opening a section or ')' closing the domain")
        if t.peek():
            raise t.error("the end of the file after the domain")
        return DomainModel(
            name, tuple(self.requirements), self.types, self.constants, self.predicates,
            self.tasks, self.actions, tuple(self.methods), t.filename,
        )

    def _one_type(self, types: tuple[str, ...], what: str, line: int) -> str:
        if len(types) != 1:
            raise HDDLError(f"{what} has an either-type; an object has one type",
                            self.t.filename, line)
        return types[0]

    def _types(self) -> None:
        t = self.t
        for name, parents, line in self.typed_list(False, "a type name"):
            if name == ROOT_TYPE:
                continue
            known = self.types.get(name, ())
            self.types[name] = tuple(dict.fromkeys((*known, *parents)))
            self.type_lines.setdefault(name, line)
        # A type named only as a parent is declared too, as a child of object.
        for parents in list(self.types.values()):
            for parent in parents:
                if parent != ROOT_TYPE and parent not in self.types:
                    self.types[parent] = (ROOT_TYPE,)
        t.take()

    def _predicates(self) -> None:
        t = self.t
        while t.peek() == "(":
            t.take()
            line = t.line()
            index = t.pos
            name = t.name("a predicate name")
            if name in self.predicates:
                raise t.fail(f"predicate {name!r} is declared twice", index)
            params = []
            for var, types, _ in self.typed_list(True, "a variable (?name)"):
                params.append(Parameter(var, types))
            t.take()
            self.predicates[name] = Predicate(name, tuple(params), line)
        t.expect(")", "'(' opening a predicate or ')' closing :predicates")

    def _task(self, index: int) -> None:
        t = self.t
        line = t.line(index)
        name_index = t.pos
        name = t.name("the task's name")
        if name in self.tasks:
            raise t.fail(f"task {name!r} is declared twice", name_index)
        params: tuple[Parameter, ...] = ()
        while t.peek() != ")":
            key_index = t.pos
            key = t.take()
            if key == ":parameters":
                params = self.parameters()
            else:
                raise t.error(f"':parameters' in task {name!r}", key_index)
        t.take()
        self.tasks[name] = TaskSchema(name, params, line)

    def _action(self, index: int) -> None:
        t = self.t
        line = t.line(index)
        name_index = t.pos
        name = t.name("the action's name")
        if name in self.actions:
            raise t.fail(f"action {name!r} is declared twice", name_index)
        params: tuple[Parameter, ...] = ()
        precondition: Formula = TRUE
        effects: tuple[Literal, ...] = ()
        while t.peek() != ")":
            key_index = t.pos
            key = t.take()
            if key == ":parameters":
                params = self.parameters()
            elif key == ":precondition":
                precondition = self.formula()
            elif key == ":effect":
                effects = self.effect()
            else:
                raise t.error(f"one of :parameters, :precondition, :effect in action {name!r}",
                              key_index)
        t.take()
        self.actions[name] = Action(name, params, precondition, effects, line)

    def _method(self, index: int) -> None:
        t = self.t
        line = t.line(index)
        name = t.name("the method's name")
        what = f"method {name!r}"
        if any(m.name == name for m in self.methods):
            raise t.fail(f"{what} is declared twice", index + 1)
        values: dict[str, object] = {
            ":parameters": self.parameters,
            ":task": lambda: self.task_call(None),
            ":precondition": self.formula,
        }
        subtasks, constraints = self.read_network_keys(what, index, values)
        task = values.get(":task")
        if not isinstance(task, Subtask):
            raise t.fail(f"{what} has no :task", index)
        params = values.get(":parameters", ())
        precondition = values.get(":precondition", TRUE)
        self.methods.append(Method(
            name, params, task, precondition, constraints,  # type: ignore[arg-type]
            tuple(subtasks), line,
        ))


# -- problems ----------------------------------------------------------------------------


class _ProblemReader(_Reader):
    def __init__(self, tokens: Tokens, domain: DomainModel) -> None:
        super().__init__(tokens)
        self.domain = domain

    def read(self) -> ProblemModel:
        t = self.t
        t.expect("(", "'(define'")
        t.expect("define", "'define'")
        t.expect("(", "'(problem NAME)'")
        t.expect("problem", "'problem'")
        name = t.name("the problem's name")
        t.expect(")")
        domain_name = ""
        objects: dict[str, str] = dict(self.domain.constants)
        init: list[Atom] = []
        htn: TaskNetwork | None = None
        goal: Formula = TRUE
        while t.peek() == "(":
            t.take()
            index = t.pos
            section = t.take()
            if section == ":domain":
                domain_name = t.name("the domain's name")
                t.expect(")")
            elif section == ":requirements":
                while t.peek() != ")":
                    t.take()
                t.take()
            elif section == ":objects":
                for obj, types, line in self.typed_list(False, "an object's name"):
                    if len(types) != 1:
                        raise HDDLError(f"object {obj!r} has an either-type; an object has "
                                        f"one type", t.filename, line)
                    if obj in objects and objects[obj] != types[0]:
                        raise HDDLError(f"object {obj!r} is declared with two types, "
                                        f"{objects[obj]!r} and {types[0]!r}", t.filename, line)
                    if types[0] != ROOT_TYPE and types[0] not in self.domain.types:
                        raise HDDLError(f"object {obj!r} has the undeclared type "
                                        f"{types[0]!r}", t.filename, line)
                    objects[obj] = types[0]
                t.take()
            elif section == ":htn":
                htn = self._htn(index)
            elif section == ":init":
                while t.peek() == "(":
                    t.take()
                    line = t.line()
                    atom_index = t.pos
                    predicate = t.take()
                    if predicate == "=" or predicate in _NUMERIC:
                        raise t.fail("numeric fluents in :init are not supported", atom_index)
                    if predicate in "()" or predicate[0] in ":?":
                        raise t.error("a ground atom in :init", atom_index)
                    init.append(self.atom_body(predicate, line))
                t.expect(")", "'(' opening an atom or ')' closing :init")
            elif section == ":goal":
                goal = self.formula()
                t.expect(")", "')' closing :goal")
            elif section in (":constraints", ":metric"):
                raise t.fail(f"problem {section} is not supported", index)
            else:
                raise t.error("a problem section (:domain, :requirements, :objects, :htn, "
                              ":init, :goal)", index)
        t.expect(")", "'(' opening a section or ')' closing the problem")
        if t.peek():
            raise t.error("the end of the file after the problem")
        return ProblemModel(name, domain_name, objects, tuple(init), htn, goal, t.filename)

    def _htn(self, index: int) -> TaskNetwork:
        values: dict[str, object] = {":parameters": self.parameters}
        subtasks, constraints = self.read_network_keys("the problem's :htn", index, values)
        params = values.get(":parameters", ())
        return TaskNetwork(params, tuple(subtasks), constraints,  # type: ignore[arg-type]
                           self.t.line(index))


# -- checks --------------------------------------------------------------------------------


class _Checker:
    """Checks names, arities and variable scopes of formulas, effects and subtasks."""

    def __init__(self, domain: DomainModel, filename: str, objects: Iterable[str]) -> None:
        self.domain = domain
        self.filename = filename
        self.objects = set(objects)

    def fail(self, message: str, line: int) -> HDDLError:
        return HDDLError(message, self.filename, line)

    def check_types(self, params: Iterable[Parameter], what: str, line: int) -> None:
        for param in params:
            for type_name in param.types:
                if type_name != ROOT_TYPE and type_name not in self.domain.types:
                    raise self.fail(f"{what}: parameter {param.name} has the undeclared type "
                                    f"{type_name!r}", line)

    def check_term(self, term: str, scope: set[str], what: str, line: int) -> None:
        if is_variable(term):
            if term not in scope:
                raise self.fail(f"{what}: variable {term} is not bound (not a parameter nor "
                                f"quantified)", line)
        elif term not in self.objects:
            raise self.fail(f"{what}: {term!r} is not a declared constant or object", line)

    def check_atom(self, atom: Atom, scope: set[str], what: str, line: int) -> None:
        line = atom.line or line
        predicate = self.domain.predicates.get(atom.predicate)
        if predicate is None:
            raise self.fail(f"{what}: undeclared predicate {atom.predicate!r}", line)
        if len(atom.args) != len(predicate.parameters):
            raise self.fail(f"{what}: ({atom.predicate} ...) has {len(atom.args)} arguments; "
                            f"predicate {atom.predicate!r} takes {len(predicate.parameters)}",
                            line)
        for term in atom.args:
            self.check_term(term, scope, what, line)

    def check_formula(self, formula: Formula, scope: set[str], what: str, line: int) -> None:
        if isinstance(formula, Atom):
            self.check_atom(formula, scope, what, line)
        elif isinstance(formula, Equal):
            self.check_term(formula.left, scope, what, line)
            self.check_term(formula.right, scope, what, line)
        elif isinstance(formula, Not):
            self.check_formula(formula.formula, scope, what, line)
        elif isinstance(formula, And | Or):
            for part in formula.parts:
                self.check_formula(part, scope, what, line)
        elif isinstance(formula, Imply):
            self.check_formula(formula.condition, scope, what, line)
            self.check_formula(formula.consequence, scope, what, line)
        else:
            self.check_types(formula.variables, what, line)
            inner = scope | {v.name for v in formula.variables}
            self.check_formula(formula.body, inner, what, line)

    def check_subtask(self, sub: Subtask, scope: set[str], what: str, line: int) -> None:
        line = sub.line or line
        if sub.name in self.domain.tasks:
            arity = len(self.domain.tasks[sub.name].parameters)
        elif sub.name in self.domain.actions:
            arity = len(self.domain.actions[sub.name].parameters)
        else:
            raise self.fail(f"{what}: undeclared task {sub.name!r} (neither a :task nor an "
                            f":action)", line)
        if len(sub.args) != arity:
            raise self.fail(f"{what}: ({sub.name} ...) has {len(sub.args)} arguments; task "
                            f"{sub.name!r} takes {arity}", line)
        for term in sub.args:
            self.check_term(term, scope, what, line)


class _DomainChecker(_Checker):
    def __init__(self, domain: DomainModel) -> None:
        super().__init__(domain, domain.filename, domain.constants)

    def check(self) -> None:
        d = self.domain
        for predicate in d.predicates.values():
            self.check_types(predicate.parameters, f"predicate {predicate.name!r}",
                             predicate.line)
        for task in d.tasks.values():
            if task.name in d.actions:
                raise self.fail(f"task {task.name!r} is declared both as a :task and an "
                                f":action", task.line)
            self.check_types(task.parameters, f"task {task.name!r}", task.line)
        for action in d.actions.values():
            what = f"action {action.name!r}"
            self.check_types(action.parameters, what, action.line)
            scope = {p.name for p in action.parameters}
            self.check_formula(action.precondition, scope, f"{what}, precondition", action.line)
            for literal in action.effects:
                self.check_atom(literal.atom, scope, f"{what}, effect", action.line)
        for method in d.methods:
            self._check_method(method)

    def _check_method(self, method: Method) -> None:
        d = self.domain
        what = f"method {method.name!r}"
        self.check_types(method.parameters, what, method.line)
        scope = {p.name for p in method.parameters}
        task = method.task
        if task.name not in d.tasks:
            kind = "an action" if task.name in d.actions else "undeclared"
            raise self.fail(f"{what}: its :task {task.name!r} is {kind}, not a compound task "
                            f"declared with (:task ...)", task.line or method.line)
        self.check_subtask(task, scope, f"{what}, :task", method.line)
        self.check_formula(method.precondition, scope, f"{what}, precondition", method.line)
        self.check_formula(method.constraints, scope, f"{what}, constraints", method.line)
        for sub in method.subtasks:
            self.check_subtask(sub, scope, f"{what}, subtask", method.line)


class _ProblemChecker(_Checker):
    def __init__(self, domain: DomainModel, problem: ProblemModel) -> None:
        super().__init__(domain, problem.filename, problem.objects)
        self.problem = problem

    def check(self) -> None:
        p = self.problem
        empty: set[str] = set()
        for atom in p.init:
            for term in atom.args:
                if is_variable(term):
                    raise self.fail(f":init: ({atom.predicate} ...) holds the variable "
                                    f"{term}; the initial state is ground", atom.line)
            self.check_atom(atom, empty, ":init", atom.line)
        if p.htn is not None:
            scope = {param.name for param in p.htn.parameters}
            self.check_types(p.htn.parameters, ":htn", p.htn.line)
            for sub in p.htn.subtasks:
                self.check_subtask(sub, scope, ":htn, subtask", p.htn.line)
            self.check_formula(p.htn.constraints, scope, ":htn, constraints", p.htn.line)
        self.check_formula(p.goal, empty, ":goal", 0)
