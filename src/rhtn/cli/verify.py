"""``rhtn verify DOMAIN PROBLEM PLAN``: is a plan in the IPC 2020 format a solution?

    rhtn plan domain.hddl p01.hddl --out p01.plan
    rhtn verify domain.hddl p01.hddl p01.plan

The verifier (:mod:`rhtn.hddl.verify`) shares no matching code with the planner: it
checks every action applicable in turn, every decomposition an instance of its method
(subtasks in the method's order, the method's precondition true where its first action
runs), the root tasks the problem's, every action used once, and the goal. It prints
one line: ``valid: ...`` (exit status 0) or ``invalid: FILE line N: why`` naming the
first line at fault (exit status 1). A domain, problem or plan that cannot be read is
bad input: one line on stderr, exit status 2.
"""

from __future__ import annotations

import argparse

HELP = "Check that a plan in the IPC 2020 format solves an HDDL problem (exit 0 valid, 1 not)."


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Declare ``rhtn verify``'s arguments."""
    parser.add_argument("domain", metavar="DOMAIN", help="the HDDL domain file")
    parser.add_argument("problem", metavar="PROBLEM", help="the HDDL problem file")
    parser.add_argument("plan", metavar="PLAN", help="the plan, in the IPC 2020 format")


def main(args: argparse.Namespace) -> int:
    """Print the verdict; 0 when the plan is valid, 1 when it is not."""
    from rhtn.hddl.verify import verify_files

    verdict = verify_files(args.domain, args.problem, args.plan)
    print(("valid: " if verdict.valid else "invalid: ") + verdict.message)
    return 0 if verdict.valid else 1
