"""Helpers shared by every feature's figures: pyplot imported lazily, dB, log-frequency ticks.

The figures themselves live with their features (``design/plots.py``, ``ring/plots.py``, ...);
each returns a Figure and :func:`dvatool.io.files.figure_bytes` writes it. No module of the
library chooses a matplotlib backend: the command line does (Agg), a notebook keeps its own.
"""

from __future__ import annotations

import contextlib
import functools
import inspect
import threading
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

import numpy as np

P = TypeVar("P", bound=Callable[..., Any])


def pyplot_module() -> Any:
    """``matplotlib.pyplot``, imported on the first figure only (the CLI starts faster)."""
    import matplotlib.pyplot as plt

    return plt


_SHARED = threading.local()  # this thread's figures of the open shared_figures(), or None


@contextlib.contextmanager
def shared_figures() -> Iterator[None]:
    """Within: a figure of a :func:`shared` plot function is drawn once, whoever asks for it.

    ``dvatool batch --plots --report`` writes a config's figures as PNG (the commands'
    files) and then as SVG (its report): the second ask returns the Figure the first drew, and
    its layout is kept (matplotlib's constrained layout, about half the cost of writing a
    figure, is not done again). Per thread: a Dask worker runs configs in threads.
    """
    previous = getattr(_SHARED, "memo", None)
    _SHARED.memo = {}
    try:
        yield
    finally:
        _SHARED.memo = previous


def _identity(value: Any) -> Any:
    """A plot argument as a memo key: a number or text by value, a sequence element by
    element, anything else (a result record) by identity."""
    if value is None or isinstance(value, bool | int | float | str):
        return value
    if isinstance(value, list | tuple):
        return (type(value).__name__, tuple(_identity(v) for v in value))
    return ("id", id(value))


def shared(plot: P) -> P:
    """Mark a plot function whose figure :func:`shared_figures` draws once (outside it, the
    function is called as it is)."""
    signature = inspect.signature(plot)

    @functools.wraps(plot)
    def drawn_once(*args: Any, **kwargs: Any) -> Any:
        memo = getattr(_SHARED, "memo", None)
        if memo is None:
            return plot(*args, **kwargs)
        bound = signature.bind(*args, **kwargs)
        bound.apply_defaults()
        key = (plot.__module__, plot.__qualname__) + tuple(
            (k, _identity(v)) for k, v in bound.arguments.items()
        )
        if key in memo:
            figure = memo[key][0]
            # written once already (every caller writes the figure it asks for at once): its
            # axes are where the layout put them, and stay there (no layout engine; the rc
            # keys that would put one back are held off)
            import matplotlib

            with matplotlib.rc_context(
                {"figure.autolayout": False, "figure.constrained_layout.use": False}
            ):
                figure.set_layout_engine(None)
            return figure
        figure = plot(*args, **kwargs)
        memo[key] = (figure, bound.arguments)  # the arguments kept: their ids stay theirs
        return figure

    return drawn_once  # type: ignore[return-value]


def with_absorbers(count: int) -> str:
    """The legend of a curve with ``count`` absorbers installed: "with absorber" for one,
    "with absorbers" for several (the seed's figures say "with absorber" for its one)."""
    return "with absorbers" if count > 1 else "with absorber"


def db(values: np.ndarray, reference: float = 1.0) -> np.ndarray:
    """20 log10(|values| / reference). [dB]"""
    return 20.0 * np.log10(np.abs(values) / reference)


def plain_log_ticks(ax: Any) -> None:
    """Log frequency axis labelled 100, 200, 500 rather than 10^2."""
    from matplotlib.ticker import FuncFormatter, LogLocator

    ax.xaxis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    ax.xaxis.set_major_formatter(FuncFormatter(lambda x, _: f"{x:g}"))
    ax.xaxis.set_minor_formatter(FuncFormatter(lambda x, _: ""))


MAX_TITLE_LINES = 3  # a longer title is cut with an ellipsis: the plot keeps its room


def wrap_title(owner: Any, text: str, fontsize: float = 10.0) -> str:
    """``text`` wrapped into lines that fit the width of ``owner`` (an Axes, or a Figure for a
    suptitle) at ``fontsize`` [pt], at most :data:`MAX_TITLE_LINES` lines, cut with "…": a
    config's name makes titles of any length (a megabyte name would take matplotlib's layout
    minutes and leave no room for the axes), which constrained layout does not shrink.
    DejaVu Sans averages under 0.58 em per character of mixed text; the axes width is its
    position before layout (close to the final one)."""
    import textwrap

    from matplotlib.axes import Axes

    if isinstance(owner, Axes):
        width_in = owner.figure.get_figwidth() * owner.get_position().width
    else:
        width_in = owner.get_figwidth() * 0.95
    chars = max(int(width_in * 72.0 / (0.58 * fontsize)), 24)
    budget = chars * MAX_TITLE_LINES  # characters that can show
    given = text.splitlines()
    cut = len(given) > MAX_TITLE_LINES or any(len(line) > budget for line in given)
    lines: list[str] = []
    for line in given[:MAX_TITLE_LINES]:
        # cut before wrapping: textwrap of a megabyte is slow, and the rest is not drawn
        lines += textwrap.wrap(line[:budget], chars, break_on_hyphens=False) or [""]
    if cut or len(lines) > MAX_TITLE_LINES:
        lines = lines[:MAX_TITLE_LINES]
        lines[-1] = lines[-1][: chars - 1].rstrip() + "…"
    return "\n".join(lines)
