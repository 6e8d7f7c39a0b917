"""The actuation of ANY rig package, identified on the twin itself (issue 29): how the force
on the floater answers the force the PLC is given and the floater's own motion, through the
package's own PLC, drives, springs and sensors. No PLC, drive or spring is written here.

Two periodic multisine runs of the rig and its PLC without a FEM (rthmt_mj/loop/held_rig.py,
the package's own start-up; the waves off, so that the environmental drives hold):

The runs start as the package's start-up starts an RTHMT run; the periods fitted begin after
its start ramp (rthmt.rampstep_cycles) and SETTLE_S.

* **held**: the floater held by the grip, the PLC given the force F_h(t) where the link
  writes the FEM's ([[coupled]] from_fem);
* **moved**: the PLC given no force, the floater driven on a path x(t) by the grip.

At every excited frequency (the first harmonic over whole periods, model scale, e^{i w t})
the force of the springs on the floater (rthmt_mj/rig/springs.py: each towards its drive's
side, true tensions) and every drive's position are, for small motions,

    F_s = A(i w) x + B(i w) F_h,      x_d = Dx(i w) x + Df(i w) F_h   (per drive)

A from the moved run (F_h = 0), B = (F_s - A x) / F_h from the held one (the grip lets the
floater move a little). Time stamps as the loop has them: F_h is held from the scan at t_k,
x and F_s are read at the cycle's end t_k + dt; the link's H(i w) maps the position at the
scan to the held force (rthmt_mj.design.stability.link_response), so that in the loop
F_h = -K(i w) H(i w) x and the floater of mass m obeys

    -m w^2 x = F_s - i w c_f x  =>  Z(i w) = -m w^2 + i w c_f - A + B K H = 0,

with c_f the floater friction's equivalent damping. A model derived from a thesis PLC had
these in closed form; here they are measured, so that a lab's own ST (a one-spring rig, a
force loop, a cable pair) is modelled as it runs. Between the excited lines A, B, Dx and Df
are interpolated in log frequency (magnitude and unwrapped phase); outside the band they
are held at its ends.

The identification is the package's and the scenario's rig, drive and actuation settings
(not the FEM, the link or the floater's mass): cached on disk by those
(RTHMT_ACTUATION_CACHE, default ~/.cache/rthmt_mj/actuation; "off" turns it off).
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math

import numpy as np

from ..diskcache import cache_folder, cached

# the multisine [choice]: a 20 s period (lines 0.05 Hz apart), 48 lines log-spaced from
# 0.1 to 40 Hz (the loop's band 0.5-20 Hz of design.stability and the waves below it, with
# margin), Schroeder phases (a low crest factor); 3 s to settle after the start-up, then two
# periods fitted
PERIOD_S = 20.0
LINES = 48
BAND_HZ = (0.1, 40.0)
SETTLE_S = 3.0
PERIODS = 2
# the amplitudes [choice]: per line so that the sum's RMS is 0.3 N (held) and 0.3 mm (moved):
# the drives must stay linear (at 5 N / 10 mm the thesis drive saturates and its identified
# stroke came out 24 % short; at 1 N / 1 mm 4 %), yet the signal must stay well above a 1 um
# encoder bit and a force ring's noise; the loop near its stability boundary oscillates at
# this size
FORCE_RMS_N = 0.3
MOTION_RMS_M = 3.0e-4
CACHE = cache_folder("RTHMT_ACTUATION_CACHE", "actuation")
VERSION = 2  # bump when the identification changes: the cache's key carries it


def line_frequencies_hz(period_s: float = PERIOD_S, lines: int = LINES,
                        band_hz: tuple = BAND_HZ) -> np.ndarray:
    """The excited frequencies: whole multiples of 1 / period_s, log-spaced over the band
    (duplicates after rounding dropped)."""
    k = np.unique(np.round(np.geomspace(band_hz[0] * period_s, band_hz[1] * period_s, lines)))
    return k[k >= 1] / period_s


def multisine(freqs_hz: np.ndarray, rms: float):
    """``f(t)``: the sum of sines at ``freqs_hz`` with Schroeder's phases, RMS ``rms``, and
    its derivative; zero before t = 0."""
    n = len(freqs_hz)
    amp = rms * math.sqrt(2.0 / n)
    phase = -math.pi * np.arange(n) * (np.arange(n) + 1) / n
    w = 2 * math.pi * np.asarray(freqs_hz)

    def f(t):
        return float(amp * np.sin(w * t + phase).sum()) if t >= 0 else 0.0

    def df(t):
        return float(amp * (w * np.cos(w * t + phase)).sum()) if t >= 0 else 0.0
    return f, df


def _phasors(t: np.ndarray, y: np.ndarray, freqs_hz: np.ndarray) -> np.ndarray:
    """Y(w) with y ~ Re[Y e^{i w t}] at each frequency (whole periods of the multisine)."""
    e = np.exp(-2j * math.pi * np.outer(freqs_hz, t))
    return 2.0 * (e @ (y - y.mean())) / len(t)


def _identify(s, dof: int = 0) -> dict:
    from ..loop.held_rig import QualificationRun

    freqs = line_frequencies_hz()
    dt = s.cycle_s
    # t counts from the release (runRTHMT): the start-up before it, then the multisine; the
    # whole periods fitted after the start's ramp (rthmt.rampstep_cycles) and SETTLE_S
    fit_from = s.rthmt.rampstep_cycles * dt + SETTLE_S
    duration = s.rthmt.run_s + fit_from + PERIODS * PERIOD_S + 0.1

    def run(command, path):
        bench = QualificationRun(s)
        data = bench.run(duration, command, path, dof=dof)
        if data["trip"] is not None:
            t, cause, fault = data["trip"]
            from ..errors import RthmtError

            raise RthmtError(f"the actuation's identification tripped at t = {t:.3f} s "
                             f"(cause {cause}{', ' + fault if fault else ''})")
        t = data["t_s"]
        keep = (t >= fit_from) & (t < fit_from + PERIODS * PERIOD_S - 0.5 * dt)
        held = _phasors(t[keep], data["command_n"][keep], freqs)
        x = _phasors(t[keep] + dt, data["surge_m"][keep], freqs)
        f = _phasors(t[keep] + dt, data["true_n"][keep], freqs)
        drives = [_phasors(t[keep] + dt, data["drives_m"][keep, i], freqs)
                  for i in range(data["drives_m"].shape[1])]
        return held, x, f, drives

    force, _ = multisine(freqs, FORCE_RMS_N)
    motion, velocity = multisine(freqs, MOTION_RMS_M)
    zero = lambda t: 0.0  # noqa: E731
    h_held, x_held, f_held, d_held = run(force, None)
    _, x_moved, f_moved, d_moved = run(zero, lambda t: (motion(t), velocity(t)))
    A = f_moved / x_moved
    B = (f_held - A * x_held) / h_held
    Dx = [d / x_moved for d in d_moved]
    Df = [(d - dx * x_held) / h_held for d, dx in zip(d_held, Dx)]

    def pack(z):
        return {"re": [float(v) for v in np.real(z)], "im": [float(v) for v in np.imag(z)]}

    return {"freqs_hz": [float(f) for f in freqs], "A_n_per_m": pack(A), "B": pack(B),
            "Dx": [pack(z) for z in Dx], "Df_m_per_n": [pack(z) for z in Df]}


def _key(s) -> str:
    """What the identification depends on: the package's files, the rig, drive and
    actuation sections, the PLC cycle, the grip, the scales, the start-up's keys."""
    from ..rig.package import _chain, package_of

    pkg = package_of(s.rig)
    files = sorted(set(_chain(pkg.folder)) | {pkg.model, pkg.io_map, *pkg.extra_io_maps})
    sources = [pkg.plc_sources, *pkg.extra_sources]
    for src in sources:
        files += sorted(src.rglob("*")) if src.is_dir() else [src]
    h = hashlib.sha256()
    for f in files:
        if f.is_file():
            h.update(str(f).encode())
            h.update(f.read_bytes())
    # the mass does not enter (the floater is held or moved), the link and the FEM neither
    rig = dataclasses.replace(s.rig, carriage_mass_kg=0.0)
    parts = {"v": VERSION, "files": h.hexdigest(),
             "multisine": [PERIOD_S, LINES, list(BAND_HZ), SETTLE_S, PERIODS, FORCE_RMS_N,
                           MOTION_RMS_M], "rig": dataclasses.asdict(rig),
             "drive": dataclasses.asdict(s.drive), "actuation": dataclasses.asdict(s.actuation),
             "cycle_s": s.cycle_s, "scale": dataclasses.asdict(s.scale),
             "grip": [s.qualification.hold_stiffness_n_per_m,
                      s.qualification.hold_damping_n_s_per_m, s.qualification.start_s],
             "rthmt": dataclasses.asdict(dataclasses.replace(s.rthmt, waves="none"))}
    return "actuation-" + hashlib.sha256(json.dumps(parts, sort_keys=True, default=str)
                                         .encode()).hexdigest()


def identify(s, dof: int = 0) -> dict:
    """The identified actuation of scenario ``s``'s rig along its coupled DOF ``dof`` (the
    others held; module docstring), from the cache or measured (two runs of the rig and its
    PLC, ~2 x 44 s of rig time)."""
    quiet = dataclasses.replace(s, rthmt=dataclasses.replace(s.rthmt, waves="none",
                                                             decay_release_m=0.0,
                                                             decay_release_dof_m=[]),
                                water=dataclasses.replace(s.water, waves="none"))
    return cached(CACHE, f"{_key(quiet)}-{dof}", lambda: _identify(quiet, dof))


def _complex(p: dict) -> np.ndarray:
    return np.asarray(p["re"]) + 1j * np.asarray(p["im"])


def on_grid(ident: dict, freqs_hz) -> dict:
    """A, B, Dx, Df at ``freqs_hz`` (interpolated in log frequency: magnitude and unwrapped
    phase; held at the band's ends)."""
    f = np.asarray(ident["freqs_hz"])
    lf, lq = np.log(f), np.log(np.clip(np.asarray(freqs_hz, float), 1e-9, None))

    def fine(z):
        z = _complex(z)
        mag = np.interp(lq, lf, np.log(np.maximum(np.abs(z), 1e-300)))
        ph = np.interp(lq, lf, np.unwrap(np.angle(z)))
        return np.exp(mag + 1j * ph)

    return {"A": fine(ident["A_n_per_m"]), "B": fine(ident["B"]),
            "Dx": [fine(z) for z in ident["Dx"]], "Df": [fine(z) for z in ident["Df_m_per_n"]]}
