"""Figure habits shared by the reports and campaign plots: legends beside the axes (never on
the data), a labelled time axis on every time panel with full scale on top, the trip marked in
every panel, text wrapped to the page, PNG and SVG written together.

The SVG keeps its text as text (``svg.fonttype = none``): a lab can edit the labels, and tests
read them back."""
from __future__ import annotations

import textwrap
from pathlib import Path

TRIP_COLOUR = "tab:red"
LIMIT_COLOUR = "0.35"
TEXT_WIDTH_CHARS = 120  # monospace characters per line of a text panel at 12 in and 8.5 pt


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    plt.rcParams["svg.fonttype"] = "none"
    return plt


def legend_beside(ax, **kwargs) -> None:
    """The legend to the right of the axes, outside the data."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
                  fontsize=8, **kwargs)


def time_axes(ax, time_scale: float | None = None) -> None:
    """Model-scale time below; full-scale time above when the run has a full scale
    (``time_scale``: full-scale seconds per model-scale second, from rthmt_mj.scaling)."""
    ax.set_xlabel("time [s], model scale")
    ax.grid(alpha=0.3)
    if time_scale:
        top = ax.secondary_xaxis("top", functions=(lambda t: t * time_scale,
                                                   lambda t: t / time_scale))
        top.set_xlabel(f"time [s], full scale (model x {time_scale:.3g})", fontsize=8)
        top.tick_params(labelsize=8)


def mark_trip(ax, trip_time_s: float | None, cause: str | None = None) -> None:
    """A red line at the trip, named in the legend (with its cause when given)."""
    if trip_time_s is not None:
        label = f"trip at {trip_time_s:.3f} s"
        if cause:
            label += ":\n" + "\n".join(textwrap.wrap(cause, 26))
        ax.axvline(trip_time_s, color=TRIP_COLOUR, lw=1.2, ls="-", label=label)


def wrap(lines: list[str], width: int = TEXT_WIDTH_CHARS) -> list[str]:
    out = []
    for line in lines:
        out += textwrap.wrap(line, width, subsequent_indent="    ") or [""]
    return out


def text_panel(ax, lines: list[str]) -> None:
    ax.axis("off")
    ax.text(0.0, 1.0, "\n".join(lines), va="top", ha="left", family="monospace",
            fontsize=8.5, transform=ax.transAxes)


def save_figure(fig, path: Path, dpi: int = 100, svg: bool = True) -> Path:
    """``path`` (PNG) and the same figure as SVG beside it, each written under a temporary
    name and renamed."""
    plt = pyplot()
    path = Path(path)
    outs = [path] + ([path.with_suffix(".svg")] if svg else [])
    for out in outs:
        tmp = out.with_name(out.stem + ".tmp" + out.suffix)
        fig.savefig(tmp, dpi=dpi)
        tmp.replace(out)
    plt.close(fig)
    return path


def texts_outside(fig) -> list[str]:
    """What of a drawn figure reaches past its edge (for tests and a last check): each axes
    with its drawn tick labels, titles and legend, and every other visible text. (Tick labels
    are checked through their axes: matplotlib keeps labels of ticks outside the view, which
    it does not draw.)"""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    box = fig.bbox

    def outside(e):
        return e.x0 < box.x0 - 1 or e.y0 < box.y0 - 1 or e.x1 > box.x1 + 1 or e.y1 > box.y1 + 1

    all_axes = list(fig.axes) + [c for ax in fig.axes for c in getattr(ax, "child_axes", [])]
    ticks = {id(label) for ax in all_axes for axis in (ax.xaxis, ax.yaxis)
             for tick in axis.get_major_ticks() + axis.get_minor_ticks()
             for label in (tick.label1, tick.label2)}
    bad = [f"axes {ax.get_title()!r}" for ax in fig.axes
           if ax.get_visible() and outside(ax.get_tightbbox(renderer))]
    for text in fig.findobj(lambda a: hasattr(a, "get_text") and hasattr(a, "get_window_extent")):
        if id(text) in ticks or not text.get_visible() or not text.get_text().strip():
            continue
        if outside(text.get_window_extent(renderer)):
            bad.append(text.get_text())
    return bad
