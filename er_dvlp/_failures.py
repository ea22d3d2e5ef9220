"""How a misbehaving plugin is reported: short traceback lines and marked interrupts.

Private helpers of :mod:`er_dvlp.plugins` and :mod:`er_dvlp.host`.
"""

from __future__ import annotations

import traceback
from collections.abc import Callable

__all__ = ["MAX_FRAMES", "mark_interrupt", "short_traceback"]

#: Traceback lines shown of a plugin failure at most: the first and last frames stay
#: (an infinite recursion is a few lines, not thousands).
MAX_FRAMES = 6
_MAX_TEXT = 400


def _internal(filename: str) -> bool:
    return filename.startswith("<frozen importlib") or "/importlib/" in filename


def short_traceback(exc: BaseException, *, keep: Callable[[str], bool] | None = None,
                    skip_first: bool = False, only_trace: bool = False) -> str:
    """The traceback of ``exc`` cut to what helps the plugin's author.

    ``keep``: frames to show (e.g. those of the plugin file); without a match, every
    frame that is not the import machinery. ``skip_first`` drops the caller's own frame.
    At most :data:`MAX_FRAMES` frames (first and last ones, the count of the rest), then
    the exception line unless ``only_trace``.
    """
    frames = list(traceback.extract_tb(exc.__traceback__))
    if skip_first:
        frames = frames[1:]
    sel = [f for f in frames if keep(f.filename)] if keep is not None else []
    if not sel:
        sel = [f for f in frames if not _internal(f.filename)]
    # runs of one frame (a recursion) become one line and a count
    runs: list[tuple[traceback.FrameSummary, int]] = []
    for f in sel:
        if runs and (runs[-1][0].filename, runs[-1][0].lineno, runs[-1][0].name) == (
                f.filename, f.lineno, f.name):
            runs[-1] = (runs[-1][0], runs[-1][1] + 1)
        else:
            runs.append((f, 1))
    shown = runs
    if len(runs) > MAX_FRAMES:
        shown = [*runs[:MAX_FRAMES // 2], (None, len(runs) - MAX_FRAMES),  # type: ignore[list-item]
                 *runs[-(MAX_FRAMES // 2):]]
    lines: list[str] = []
    for f, count in shown:
        if f is None:
            lines.append(f"  ... {count} more frames ...\n")
            continue
        lines.append(f'  File "{f.filename}", line {f.lineno}, in {f.name}\n')
        if f.line:
            lines.append(f"    {f.line.strip()}\n")
        if count > 1:
            lines.append(f"  [the same call {count - 1} more times]\n")
    if not only_trace:
        text = "".join(traceback.format_exception_only(type(exc), exc)).rstrip()
        if len(text) > _MAX_TEXT:
            text = text[:_MAX_TEXT] + " ..."
        lines.append(text)
    return "".join(lines).rstrip()


def mark_interrupt(exc: KeyboardInterrupt, where: str) -> KeyboardInterrupt:
    """Record where a Ctrl-C (``KeyboardInterrupt``) hit: a note, ``exc.er_dvlp_where``
    and, if it has none, its ``args``. The interrupt itself goes on (re-raise it)."""
    exc.er_dvlp_where = where  # type: ignore[attr-defined]
    exc.add_note(f"interrupted in {where}")
    if not exc.args:
        exc.args = (where,)  # the CLI prints "interrupted (<where>)"
    return exc
