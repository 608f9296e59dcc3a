"""``dvatool batch --plots --report`` draws a figure once: a ``@shared`` plot function asked
twice inside :func:`dvatool.io.plotting.shared_figures` returns the Figure it drew, which keeps
the layout of its first writing; outside, every call draws anew."""

from __future__ import annotations

import io

import matplotlib.pyplot as plt
import numpy as np

from dvatool.io.files import figure_bytes
from dvatool.io.plotting import shared, shared_figures

CALLS: list[object] = []


@shared
def plot_line(record: dict, points: int = 50, *, label: str = "with absorber") -> object:
    CALLS.append(record)
    fig, ax = plt.subplots(figsize=(4.0, 3.0), layout="constrained")
    x = np.linspace(0.0, 1.0, points)
    ax.plot(x, record["gain"] * x, label=label)
    ax.set_xlabel("frequency [Hz]")
    ax.legend()
    return fig


def test_outside_every_call_draws() -> None:
    CALLS.clear()
    record = {"gain": 2.0}
    assert plot_line(record) is not plot_line(record)
    assert len(CALLS) == 2


def test_inside_the_same_arguments_give_the_same_figure() -> None:
    CALLS.clear()
    a, b = {"gain": 2.0}, {"gain": 2.0}  # equal, but two records: two figures
    with shared_figures():
        first = plot_line(a)
        png = figure_bytes(first, "png")
        assert plot_line(a, 50) is first  # the default given or not: the same call
        assert plot_line(a, label="with absorber") is first
        assert plot_line(a, points=60) is not first
        assert plot_line(b) is not first
        assert plot_line(a, label="with absorbers") is not first
    assert len(CALLS) == 4
    assert plot_line(a) is not first  # the scope closed
    assert png.startswith(b"\x89PNG")


def test_second_writing_keeps_the_first_layout() -> None:
    record = {"gain": 3.0}
    with shared_figures():
        fig = plot_line(record)
        figure_bytes(fig, "png")
        laid_out = [ax.get_position().bounds for ax in fig.axes]
        again = plot_line(record)
        assert again.get_layout_engine() is None
        buf = io.BytesIO()
        again.savefig(buf, format="svg")
        assert [ax.get_position().bounds for ax in again.axes] == laid_out
    assert buf.getvalue().lstrip().startswith(b"<?xml")
