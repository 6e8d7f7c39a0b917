"""Plots of ``rthmt fem restoring``: force and stiffness against offset, and the line profiles
(full scale). PNG, SVG or PDF by the file's suffix."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import RthmtError

FORMATS = (".png", ".svg", ".pdf")


def restoring_plot(result: dict, path: str | Path) -> Path:
    path = Path(path)
    if path.suffix.lower() not in FORMATS:
        raise RthmtError(f"--plot {path}: use a .png, .svg or .pdf file")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    off = np.asarray(result["offsets_m"])
    srt = np.argsort(off)
    axis = result["axis"]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.8), constrained_layout=True)
    ax1.plot(off[srt], np.asarray(result["force_axis_N"])[srt] / 1e3, "o-", color="C0",
             label=f"force F{axis}")
    ax1.set_xlabel(f"offset of the coupled points along {axis} (m, full scale)")
    ax1.set_ylabel(f"line force on the coupled points F{axis} (kN)", color="C0")
    ax1.grid(True, alpha=0.3)
    if "stiffness_N_per_m" in result:
        tw = ax1.twinx()
        tw.plot(off[srt], np.asarray(result["stiffness_N_per_m"])[srt] / 1e3, "s--",
                color="C3", label="stiffness -dF/dx")
        tw.set_ylabel("restoring stiffness -dF/dx (kN/m)", color="C3")
    ax1.set_title("restoring force and stiffness")
    for i in srt:
        for n, nodes in enumerate(result["profiles_xyz_m"][i]):
            X = np.asarray(nodes)
            s = np.linalg.norm(X[:, :2] - X[0, :2], axis=1)
            color = plt.cm.viridis(float(np.searchsorted(off[srt], off[i])) / max(len(off) - 1, 1))
            ax2.plot(s, X[:, 2], "-", color=color, lw=1.2,
                     label=f"{off[i]:+g} m" if n == 0 else None)
            td = result["lines"][n]["touchdown_from_anchor_m"][i]
            if td is not None:
                ax2.plot([td], [X[0, 2]], "v", color=color, ms=5)
    ax2.set_xlabel("horizontal distance from the anchor (m)")
    ax2.set_ylabel("z (m)")
    ax2.set_title("line profiles (triangles: touchdown)")
    ax2.grid(True, alpha=0.3)
    ax2.legend(title="offset", fontsize=8, loc="upper left", ncol=2)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
