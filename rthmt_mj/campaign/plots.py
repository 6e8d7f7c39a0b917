"""Campaign plots: a heat map for two swept keys, distributions over seeds."""
from __future__ import annotations

from pathlib import Path

import numpy as np


def _numeric(values):
    out = []
    for v in values:
        if isinstance(v, bool):
            out.append(float(v))
        elif isinstance(v, (int, float)):
            out.append(float(v))
        elif v == "completed":
            out.append(1.0)
        elif v in ("tripped", "failed"):
            out.append(0.0)
        else:
            out.append(np.nan)
    return np.array(out)


def campaign_plots(campaign, rows: list[dict], out_dir: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    made = []
    metric = campaign.metrics[0] if campaign.metrics else None
    if metric is None or not rows:
        return made
    grid_keys = [k for k in campaign.swept if all(f"param:{k}" in r for r in rows)]
    values = _numeric([r.get(f"metric:{metric}") for r in rows])
    if len(grid_keys) >= 2:
        kx, ky = grid_keys[:2]
        xs = sorted({r[f"param:{kx}"] for r in rows})
        ys = sorted({r[f"param:{ky}"] for r in rows})
        heat = np.full((len(ys), len(xs)), np.nan)
        for r, v in zip(rows, values):
            i, j = ys.index(r[f"param:{ky}"]), xs.index(r[f"param:{kx}"])
            heat[i, j] = v if np.isnan(heat[i, j]) else np.nanmean([heat[i, j], v])
        fig, ax = plt.subplots(figsize=(7, 5))
        im = ax.imshow(heat, origin="lower", aspect="auto", cmap="viridis")
        ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs])
        ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys])
        ax.set_xlabel(kx)
        ax.set_ylabel(ky)
        fig.colorbar(im, label=metric + (" (1 = completed)" if metric == "outcome" else ""))
        ax.set_title(f"{campaign.name}: {metric}")
        fig.tight_layout()
        path = out_dir / "heatmap.png"
        fig.savefig(path, dpi=90)
        plt.close(fig)
        made.append(path)
    seeds = {r["seed"] for r in rows}
    if len(seeds) > 1:
        fig, axes = plt.subplots(1, len(campaign.metrics), figsize=(4 * len(campaign.metrics), 3.5),
                                 squeeze=False)
        for ax, key in zip(axes[0], campaign.metrics):
            v = _numeric([r.get(f"metric:{key}") for r in rows])
            v = v[np.isfinite(v)]
            if len(v):
                ax.hist(v, bins=min(20, max(5, len(v) // 2)))
            ax.set_title(f"{key} over {len(seeds)} seeds")
        fig.tight_layout()
        path = out_dir / "distributions.png"
        fig.savefig(path, dpi=90)
        plt.close(fig)
        made.append(path)
    return made
