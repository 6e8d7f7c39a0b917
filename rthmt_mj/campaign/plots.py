"""Campaign plots: a heat map over two swept keys (the outcome as categories, with the trip
time or a metric written in each cell), and the distribution of each metric over the runs."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..record.figure import pyplot, save_figure

OUTCOMES = ("completed", "tripped", "failed", "mixed")
OUTCOME_COLOURS = {"completed": "#4daf4a", "tripped": "#e41a1c", "failed": "#999999",
                   "mixed": "#ffbf00"}


def axis_label(key: str) -> str:
    """A metric's name with its unit, read from the name's SI suffix."""
    units = (("_ms", "ms"), ("_s", "s"), ("_m", "m"), ("_n", "N"), ("_kg", "kg"),
             ("_m_per_s", "m/s"))
    for suffix, unit in sorted(units, key=lambda u: -len(u[0])):
        if key.endswith(suffix):
            return f"{key} [{unit}]"
    if key.endswith("_pct"):  # J2_pct..J5_pct: the benchmark's criteria in per cent
        return f"{key} [%]"
    if key in ("J2", "J3", "J4", "J5") or key.startswith(("J2_", "J3_", "J4_", "J5_")):
        return f"{key} [normalized error]"
    return key


def outcome_of(row: dict) -> str:
    if row.get("status") == "failed":
        return "failed"
    return row.get("outcome") or row.get("metric:outcome") or "completed"


def _number(value):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return np.nan
    return float(value)


def _trip_time(row: dict):
    value = row.get("trip_time_s", row.get("metric:trip_time_s"))
    return _number(value)


def _cell_metric(campaign) -> str | None:
    """The metric written in the completed cells: the first numeric one asked for."""
    for key in campaign.metrics:
        if key not in ("outcome", "trip_time_s", "trip_cause"):
            return key
    return None


def heatmap(campaign, rows: list[dict], kx: str, ky: str):
    """The figure: one cell per (kx, ky), coloured by outcome (``mixed`` when the seeds of a
    cell differ), with the mean trip time of a tripped cell or the metric of a completed one."""
    plt = pyplot()
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    xs = sorted({r[f"param:{kx}"] for r in rows})
    ys = sorted({r[f"param:{ky}"] for r in rows})
    cells: dict[tuple[int, int], list[dict]] = {}
    for r in rows:
        cells.setdefault((ys.index(r[f"param:{ky}"]), xs.index(r[f"param:{kx}"])), []).append(r)
    metric = _cell_metric(campaign)
    codes = np.full((len(ys), len(xs)), np.nan)
    labels = {}
    for (i, j), group in cells.items():
        outcomes = {outcome_of(r) for r in group}
        outcome = outcomes.pop() if len(outcomes) == 1 else "mixed"
        codes[i, j] = OUTCOMES.index(outcome)
        n = len(group)
        trips = [t for t in (_trip_time(r) for r in group) if np.isfinite(t)]
        values = [v for v in (_number(r.get(f"metric:{metric}")) for r in group)
                  if np.isfinite(v)] if metric else []
        if outcome == "tripped":
            text = f"trip\n{np.mean(trips):.2f} s" if trips else "trip"
        elif outcome == "failed":
            text = "failed"
        elif outcome == "mixed":
            k = sum(outcome_of(r) == "tripped" for r in group)
            text = f"{k}/{n}\ntripped"
        else:
            text = f"{metric}\n{np.mean(values):.3g}" if values else ""
        if n > 1 and outcome != "mixed":
            text += f"\n({n} runs)"
        labels[(i, j)] = text
    width = max(6.0, 1.1 * len(xs) + 4.0)
    fig, ax = plt.subplots(figsize=(width, max(4.0, 0.8 * len(ys) + 2.0)), layout="constrained")
    cmap = ListedColormap([OUTCOME_COLOURS[o] for o in OUTCOMES])
    ax.imshow(np.ma.masked_invalid(codes), origin="lower", aspect="auto", cmap=cmap,
              vmin=-0.5, vmax=len(OUTCOMES) - 0.5)
    for (i, j), text in labels.items():
        ax.text(j, i, text, ha="center", va="center", fontsize=8,
                color="white" if OUTCOMES[int(codes[i, j])] == "tripped" else "black")
    ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs])
    ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys])
    ax.set_xticks(np.arange(len(xs) + 1) - 0.5, minor=True)
    ax.set_yticks(np.arange(len(ys) + 1) - 0.5, minor=True)
    ax.grid(which="minor", color="white", lw=2)
    ax.tick_params(which="minor", length=0)
    ax.set_xlabel(axis_label(kx))
    ax.set_ylabel(axis_label(ky))
    seen = sorted({OUTCOMES[int(c)] for c in codes[np.isfinite(codes)]}, key=OUTCOMES.index)
    ax.legend(handles=[Patch(color=OUTCOME_COLOURS[o], label=o) for o in seen],
              loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, title="outcome")
    ax.set_title(f"{campaign.name}: outcome of {len(rows)} runs"
                 + (f"; cells: trip time, or {metric} when completed" if metric else ""),
                 fontsize=10)
    return fig


def distributions(campaign, rows: list[dict]):
    """One panel per metric over all runs (every seed and parameter set); a panel without
    values says why."""
    plt = pyplot()
    from matplotlib.ticker import MaxNLocator

    keys = list(campaign.metrics)
    n = len(rows)
    fig, axes = plt.subplots(1, len(keys), figsize=(max(4.2 * len(keys), 6), 3.8),
                             squeeze=False, layout="constrained")
    seeds = len({r["seed"] for r in rows})
    sets = len({tuple(sorted((k, v) for k, v in r.items() if k.startswith("param:")))
                for r in rows})
    for ax, key in zip(axes[0], keys):
        raw = [r.get(f"metric:{key}") for r in rows]
        if key == "outcome":
            counts = {o: sum(outcome_of(r) == o for r in rows) for o in OUTCOMES[:3]}
            ax.bar(list(counts), list(counts.values()),
                   color=[OUTCOME_COLOURS[o] for o in counts])
            ax.set_xlabel("outcome")
            ax.set_title(f"outcome of {n} runs", fontsize=10)
        else:
            v = np.array([_number(x) for x in raw])
            v = v[np.isfinite(v)]
            ax.set_xlabel(axis_label(key))
            ax.set_title(f"{key}: {len(v)} of {n} runs", fontsize=10)
            if len(v):
                ax.hist(v, bins=min(20, max(5, len(v) // 2)), color="tab:blue")
            else:  # no axis to read: the panel only says why
                ax.set_xticks([])
                ax.set_yticks([])
            if len(v) < n:
                ax.text(0.5, 0.5 if not len(v) else 0.92, _why_missing(rows, key, len(v)),
                        ha="center", va="center" if not len(v) else "top", fontsize=8,
                        transform=ax.transAxes, wrap=True,
                        bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "0.7"})
        ax.set_ylabel("runs")
        if ax.get_yticks().size:  # an empty panel keeps no ticks
            ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax.grid(alpha=0.3)
    fig.suptitle(f"{campaign.name}: {n} runs ({seeds} seed{'s' * (seeds > 1)} x "
                 f"{sets} parameter set{'s' * (sets > 1)})", fontsize=10)
    return fig


def _why_missing(rows: list[dict], key: str, have: int) -> str:
    missing = [r for r in rows if not np.isfinite(_number(r.get(f"metric:{key}")))]
    if key == "trip_time_s":
        return "no run tripped" if not have else f"{len(missing)} runs did not trip"
    failed = sum(r.get("status") == "failed" for r in missing)
    tripped = sum(outcome_of(r) == "tripped" for r in missing)
    other = len(missing) - failed - tripped
    parts = []
    if tripped:
        parts.append(f"{tripped} tripped too early")
    if failed:
        parts.append(f"{failed} failed")
    if other:
        parts.append(f"{other} with none in summary.json"
                     + ("\n(J4/J5 need reference.enabled)" if key.startswith(("J4", "J5")) else ""))
    head = "no value in any run" if not have else f"{len(missing)} runs without a value"
    return f"{head}:\n" + ",\n".join(parts)


def campaign_plots(campaign, rows: list[dict], out_dir: Path) -> list[Path]:
    made = []
    if not campaign.metrics or not rows:
        return made
    grid_keys = [k for k in campaign.swept if all(f"param:{k}" in r for r in rows)]
    if len(grid_keys) >= 2:
        made.append(save_figure(heatmap(campaign, rows, grid_keys[0], grid_keys[1]),
                                out_dir / "heatmap.png"))
    if len({r["seed"] for r in rows}) > 1:
        made.append(save_figure(distributions(campaign, rows), out_dir / "distributions.png"))
    return made
