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
    lines: list[str] = []
    if len(sel) > MAX_FRAMES:
        head, tail = sel[:MAX_FRAMES // 2], sel[-(MAX_FRAMES // 2):]
        lines += traceback.StackSummary.from_list(head).format()
        lines.append(f"  ... {len(sel) - len(head) - len(tail)} more frames ...\n")
        lines += traceback.StackSummary.from_list(tail).format()
    else:
        lines += traceback.StackSummary.from_list(sel).format()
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
        exc.args = (f"interrupted in {where}",)
    return exc
