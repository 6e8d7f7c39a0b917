"""report.png of a qualification run (load_tracking: a Bode plot of the mooring force against
the command; disturbance_rejection: the force error over the motion and its spectrum)."""
from __future__ import annotations

from pathlib import Path


def qualification_figure(run_dir: Path, summary: dict, plt):
    import pyarrow.parquet as pq

    m = summary["metrics"]
    kind = summary["scenario"]["kind"]
    concept = m.get("concept", "?")
    fig, (a0, a1) = plt.subplots(2, 1, figsize=(9, 7), layout="constrained")
    if kind == "load_tracking":
        rows = m.get("bode") or []
        f = [r["frequency_hz"] for r in rows]
        for name, style in (("true", "o-"), ("measured", "x--")):
            if rows and f"{name}_gain" not in rows[0]:
                continue  # a rig without force rings has no measured force
            a0.semilogx(f, [20 * _log10(r[f"{name}_gain"]) for r in rows], style,
                        label=f"{name} mooring force")
            a1.semilogx(f, [r[f"{name}_phase_deg"] for r in rows], style, label=name)
        for ax, lim in ((a0, 3.0), (a1, 10.0)):
            ax.axhline(-lim, color="k", lw=0.6, ls=":")
            ax.axhline(lim, color="k", lw=0.6, ls=":")
            ax.grid(alpha=0.3, which="both")
        a0.set_ylabel("gain [dB]")
        a1.set_ylabel("phase [deg]")
        a1.set_xlabel("frequency, model scale [Hz]")
        a0.set_title(f"Load tracking, {concept}: -3 dB at "
                     f"{_hz(m.get('true_bandwidth_3db_hz'))}, 10 deg at "
                     f"{_hz(m.get('true_bandwidth_10deg_hz'))}")
        a0.legend()
    else:
        d = pq.read_table(run_dir / "qualification.parquet").to_pydict()
        t = d["t_s"]
        a0.plot(t, [x - c for x, c in zip(d["true_n"], d["command_n"])], label="true error")
        a0.plot(t, [x - c for x, c in zip(d["measured_n"], d["command_n"])], lw=0.8,
                label="load cell error")
        a0.set_xlabel("t after runRTHMT [s]")
        a0.set_ylabel("force error [N]")
        a0.set_title(f"Disturbance rejection, {concept}: RMS {m.get('true_error_rms_n', 0):.3f} N,"
                     f" peak {m.get('true_error_peak_n', 0):.3f} N")
        a0.legend()
        spec = pq.read_table(run_dir / "true_error_spectrum.parquet").to_pydict()
        a1.semilogy(spec["frequency_hz"], spec["amplitude_n"])
        a1.set_xlim(0, 10)
        a1.set_xlabel("frequency [Hz]")
        a1.set_ylabel("error amplitude [N]")
        a0.grid(alpha=0.3)
        a1.grid(alpha=0.3)
    return fig


def _log10(x: float) -> float:
    import math

    return math.log10(max(x, 1e-12))


def _hz(v) -> str:
    return "> range" if v is None else f"{v:.2f} Hz"
