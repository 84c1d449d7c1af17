"""The planner's bookkeeping for recursive ("guarded") tasks: revisit marks and the failure memo.

**Marks** (HyperTensioN's "dejavu"): each guarded task being decomposed leaves a mark on
its branch; the same task met again below it in an equal state is a loop that made no
progress, and is not decomposed. The marks form a chain up the branch, with skew-binary
jump pointers (Myers) so that any ancestor is reached in a logarithmic number of steps,
and an index of the live marks by (task, state hash), so that a revisit is looked up
among a few candidates instead of by walking the whole branch.

**The failure memo**: the search of a guarded task is a *frame*, from its expansion until
the search backtracks past it. When a frame fails without ever reaching the rest of the
task list after its task, nothing outside the task's own subtree took part, except the
marks above it that pruned something inside (its *causes*): the search from that task and
state is a function of the state and of those prunes. So the same task in an equal state
fails again wherever every cause (an equal task in an equal state) is again an ancestor
on the branch: every prune it met happens again, and further marks only prune more.

A cause is itself a frame still open above. When it fails in turn (without reaching its
rest), it is remembered too, and a cause not found again on the branch stands for its own
causes: were it not on the branch, the search would meet it and the memo would
prune it under those. So a failure that only bumped into nodes of a dead end ends up
depending on the dead end's way in alone (in a left-recursive path search, on the
ancestors that cut it off), not on the whole path it was first met on. A cause stands for
its causes when an entry is looked up, not by rewriting every entry that names it when it
fails: the rewrites cost (entries naming it) x (its causes), which on a long dead end
(Snake pb07) was most of the search's time.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from rhtn.htn.tasks import Task

Mark = tuple[Task, int, Any, Any, int, Any, Any]
"""One guarded ancestor on a branch: ``(task, state hash, state, the next mark up, depth,
jump, frame)``. ``jump`` is a mark further up (a root mark's is None); ``frame`` is the
task's :data:`Frame` when the failure memo is on, else None."""

MarkIndex = dict[tuple[Task, int], list[Mark]]
"""The live marks by (task, state hash), oldest first."""

Frame = list[Any]
"""The search of one guarded task: ``[choice count at its start, (task, state hash),
state, its mark's depth, its causes so far (by id) or None, the rest of the task list
after it, whether the search has not reached that rest yet, its remembered failure (an
:data:`Entry`) once it failed without reaching its rest, else None]``."""

START, KEY, STATE, DEPTH, CAUSES, REST, OPEN, FAILURE = range(8)

Entry = list[Any]
"""A remembered failure: ``[state, causes by id, or None for none]``."""

Failures = dict[tuple[Task, int], list[Entry]]
"""The remembered failures by (task, state hash)."""

NO_CELL = object()
"""A task list the search never reaches: what the memo watches for when no frame is open
(None cannot serve: it is the empty task list)."""


def new_mark(
    entry: tuple[Task, int], state: Any, up: Mark | None, marks_by_key: MarkIndex,
    mark_log: list[tuple[Task, int]], frame: Frame | None = None,
) -> Mark:
    """A mark for ``entry`` (a task and the hash of ``state``) in ``state`` below ``up``,
    entered in the index of live marks."""
    task, key = entry
    if up is None:
        mark: Mark = (task, key, state, None, 0, None, frame)
    else:
        # Myers' rule: jump twice as far as the mark above when its jump and its jump's
        # jump span equal distances, else one step; a root mark jumps to itself (None).
        jump = up[5]
        if jump is None:
            mark = (task, key, state, up, 1, up, frame)
        else:
            further = jump[5] if jump[5] is not None else jump
            far = further if up[4] - jump[4] == jump[4] - further[4] else up
            mark = (task, key, state, up, up[4] + 1, far, frame)
    same = marks_by_key.get(entry)
    if same is None:
        marks_by_key[entry] = [mark]
    else:
        same.append(mark)
    mark_log.append(entry)
    return mark


def find_on_branch(same: list[Mark], mark: Mark | None, state: Any) -> Mark | None:
    """The one of ``same`` (marks of one task and state hash) that is ``mark`` or above it
    and whose state equals ``state`` (the task is met again on its own branch), or None."""
    if mark is None:
        return None
    for candidate in reversed(same):
        depth = candidate[4]
        up = mark
        while up[4] > depth:
            jump = up[5]
            up = jump if jump[4] >= depth else up[3]
        if up is candidate and (candidate[2] is state or candidate[2] == state):
            return candidate
    return None


def drop_marks(marks_by_key: MarkIndex, mark_log: list[tuple[Task, int]], keep: int) -> None:
    """Forget the marks made after the first ``keep``: their branch was backtracked over."""
    while len(mark_log) > keep:
        entry = mark_log.pop()
        same = marks_by_key[entry]
        same.pop()
        if not same:
            del marks_by_key[entry]


def known_failure(
    entries: list[Entry], state: Any, mark: Mark | None, marks_by_key: MarkIndex,
) -> list[Mark] | None:
    """The marks on the branch above ``mark`` that make one remembered failure of a task
    hold again in ``state`` (its causes, met again), or None when none does."""
    for entry in entries:
        failed_in = entry[0]
        if failed_in is not state and failed_in != state:
            continue
        causes = entry[1]
        if causes is None:
            return []
        found: list[Mark] = []
        if _met_again(causes.values(), mark, marks_by_key, found):
            return found
    return None


def _met_again(
    causes: Iterable[Mark], mark: Mark | None, marks_by_key: MarkIndex, found: list[Mark],
) -> bool:
    """True when every one of ``causes`` is met again above ``mark`` (its marks are added
    to ``found``), or failed itself and its own causes are, recursively. Iterative: the
    chain of causes can be as long as the branch."""
    pending = list(causes)
    seen: set[int] = set()
    while pending:
        cause = pending.pop()
        if id(cause) in seen:
            continue
        seen.add(id(cause))
        same = marks_by_key.get((cause[0], cause[1]))
        again = None if same is None else find_on_branch(same, mark, cause[2])
        if again is not None:
            found.append(again)
            continue
        frame = cause[6]
        failure = None if frame is None else frame[FAILURE]
        if failure is None:
            return False
        if failure[1] is not None:
            pending.extend(failure[1].values())
    return True


def depend(frame: Frame, causes: Iterable[Mark]) -> None:
    """Note that ``causes`` pruned something in ``frame``'s subtree; only the marks above
    its task count (the ones below are made again by any search of the task)."""
    depth = frame[DEPTH]
    known = frame[CAUSES]
    for cause in causes:
        if cause[4] < depth:
            if known is None:
                known = frame[CAUSES] = {}
            known[id(cause)] = cause


def reach_rest(open_frames: list[Frame], cells: Any) -> Any:
    """The search reached ``cells``, the rest after the innermost open frames' tasks: those
    tasks were decomposed, so their later failures may be the rest's doing and are not
    remembered. Returns the next rest to watch for."""
    while open_frames and open_frames[-1][REST] is cells:
        open_frames.pop()[OPEN] = False
    return open_frames[-1][REST] if open_frames else NO_CELL


def close_frames(
    frames: list[Frame], open_frames: list[Frame], failed: Failures, choices: int,
    watch: Any,
) -> Any:
    """End the frames begun after the first ``choices`` choice points: the search
    backtracked past their tasks, whose subtrees failed. Remember the failures of those
    that never reached their rest (on the frame too, for the entries that name it as a
    cause), and pass their causes up to the enclosing frame. Returns the rest to watch
    for."""
    while frames and frames[-1][START] > choices:
        frame = frames.pop()
        causes = frame[CAUSES]
        if frame[OPEN]:
            open_frames.pop()  # it is the innermost open frame: frames end innermost first
            watch = open_frames[-1][REST] if open_frames else NO_CELL
            entry: Entry = [frame[STATE], causes]
            key = frame[KEY]
            entries = failed.get(key)
            if entries is None:
                failed[key] = [entry]
            else:
                entries.append(entry)
            frame[FAILURE] = entry
        if causes is not None and frames:
            depend(frames[-1], causes.values())
        # Entries may keep this frame's mark as a cause: let go of the rest it held.
        frame[REST] = None
    return watch

