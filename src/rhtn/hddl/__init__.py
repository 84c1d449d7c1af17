"""Read HDDL, the language of the IPC's HTN tracks, and plan its problems with rhtn.

- :func:`parse_domain` / :func:`read_problem` turn text into the plain model of
  :mod:`rhtn.hddl.model` (frozen dataclasses, names lower-cased), checked for
  undeclared names, wrong arities and unbound variables;
- :func:`load` (files) and :func:`parse_problem` (text) also compile the problem into a
  :class:`Problem`: an :class:`rhtn.Domain`, the initial state and task list, the goal
  (:mod:`rhtn.hddl.compiler` says how);
- every error is one :class:`HDDLError` naming the file, line (and column) and what was
  expected.

Only the standard library is imported here.
"""

from rhtn.errors import HDDLError
from rhtn.hddl.model import DomainModel, ProblemModel
from rhtn.hddl.problem import Problem, load, parse_problem
from rhtn.hddl.reader import read_domain, read_problem

parse_domain = read_domain
"""Parse and check an HDDL domain from text: ``parse_domain(text, filename=...)``."""

__all__ = [
    "DomainModel",
    "HDDLError",
    "Problem",
    "ProblemModel",
    "load",
    "parse_domain",
    "parse_problem",
    "read_domain",
    "read_problem",
]
