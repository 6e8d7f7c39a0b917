"""The mooring as the rig feels it: the FEM's static and dynamic stiffness along an axis at
model-scale frequencies, converted by rthmt_mj.scaling.

K(i w) comes from rthmt_mj.fem.stiffness.dynamic_stiffness (forced harmonic motion of the
coupled points, full scale) and the static stiffness from rthmt_mj.fem.analysis.restoring
(the secant of the restoring curve over +-amplitude). Both are taken where the run's FEM
starts: the deck's fairleads, or the lines' horizontal equilibrium for a rig package with
``fem_start = "equilibrium"`` (the 2-DOF rig: 3.4 m off the as-built fairleads, where the
16-line mooring's sway K at 2.5 Hz on the rig is 8530 + 18550i N/m against 5710 + 20120i at
the fairleads). Each forced run costs seconds to minutes, so results are kept on disk:
$RTHMT_DESIGN_CACHE ('off' disables it), else $XDG_CACHE_HOME/rthmt_mj/design, else
~/.cache/rthmt_mj/design; the key is the deck's bytes, the mesh, the seabed friction, the
start, the axis, the period and the amplitude.
"""
from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path

import numpy as np

from ..scaling import for_scenario

# the amplitude a stiffness is cached at: 3 significant digits of the full-scale metre
AMPLITUDE_DIGITS = 3


def cache_dir() -> Path | None:
    env = os.environ.get("RTHMT_DESIGN_CACHE")
    if env is not None:
        return None if env.strip().lower() in ("", "off", "0", "no") else Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "rthmt_mj" / "design"


def _round(amplitude_m: float) -> float:
    return float(f"{amplitude_m:.{AMPLITUDE_DIGITS}g}")


def _digest(*parts) -> str:
    h = hashlib.sha256(parts[0])
    h.update("|".join(str(p) for p in parts[1:]).encode())
    return h.hexdigest()[:32]


def fem_start_offset_m(s) -> tuple[float, float] | None:
    """Where the run's FEM starts, off the deck's fairleads (full scale, m): the lines'
    horizontal equilibrium when the rig package says ``fem_start = "equilibrium"``
    (rthmt_mj.loop.hybrid.HybridRun does the same), else None. Cached on disk as K is."""
    from ..loop.hybrid import deck_path, fem_system
    from ..rig.package import package_of

    if package_of(s.rig).fem_start != "equilibrium":
        return None
    deck = deck_path(s)
    f = cache_dir()
    f = None if f is None else f / f"{_digest(deck.read_bytes(), s.fem.elements_per_line, s.fem.seabed_friction, 'start')}.json"
    if f is not None and f.exists():
        try:
            return tuple(json.loads(f.read_text())["offset_m"])
        except (OSError, ValueError, KeyError):
            pass
    from ..fem.analysis import horizontal_equilibrium

    offset = horizontal_equilibrium(fem_system(s))
    if f is not None:
        try:
            f.parent.mkdir(parents=True, exist_ok=True)
            f.write_text(json.dumps({"offset_m": list(offset)}))
        except OSError:
            pass
    return offset


class FemMooring:
    """K of the scenario's deck along ``axis`` ("x" surge, "y" sway), model scale (N/m), where
    the run's FEM starts (fem_start_offset_m)."""

    def __init__(self, s, axis: str = "x"):
        from ..loop.hybrid import deck_path

        self.s, self.axis = s, axis
        self.scales = for_scenario(s)
        self.deck = deck_path(s)
        self.mesh = s.fem.elements_per_line or None
        self.friction = s.fem.seabed_friction
        self.offset = fem_start_offset_m(s)
        start = "" if self.offset is None else f"|start {self.offset[0]:.6g} {self.offset[1]:.6g}"
        self._key = _digest(self.deck.read_bytes(), self.mesh, self.friction, f"{axis}{start}")
        self._memory: dict[str, list[float]] = {}

    # ------------------------------------------------------------------ cache
    def _file(self) -> Path | None:
        d = cache_dir()
        return None if d is None else d / f"{self._key}.json"

    def _load(self) -> dict:
        f = self._file()
        if f is None or not f.exists():
            return {}
        try:
            return json.loads(f.read_text())
        except (OSError, ValueError):
            return {}  # a damaged entry is computed again

    def _store(self, entries: dict) -> None:
        f = self._file()
        if f is None:
            return
        try:
            f.parent.mkdir(parents=True, exist_ok=True)
            merged = {**self._load(), **entries}
            fd, tmp = tempfile.mkstemp(dir=f.parent, suffix=".tmp")
            with os.fdopen(fd, "w") as out:
                json.dump(merged, out)
            os.replace(tmp, f)
        except OSError:
            pass  # no cache: the numbers are the same, only slower next time

    # ------------------------------------------------------------------ stiffness
    def dynamic(self, freqs_hz, amplitude_full_m: float) -> np.ndarray:
        """K(i w) (complex, model scale N/m) at model-scale frequencies, the coupled points
        moved with ``amplitude_full_m`` (full scale)."""
        return self.cross_dynamic(freqs_hz, amplitude_full_m, self.axis)

    def cross_dynamic(self, freqs_hz, amplitude_full_m: float, force_axis: str) -> np.ndarray:
        """K_ij(i w) (model scale N/m): the force along ``force_axis`` (i) for this mooring's
        motion along its axis (j), K_ij = -dF_i / dx_j, the stiffness matrix's column; the
        same forced runs give all of it."""
        from ..fem.stiffness import dynamic_stiffness
        from .stability import k_periods

        sc = self.scales
        amp = _round(amplitude_full_m)
        periods = [round(sc.time_to_full(1.0 / float(f)), 6) for f in freqs_hz]
        tag = "" if force_axis == self.axis else force_axis
        how = k_periods(amp)  # the entry names the periods it was settled and measured over
        run = "".join(f"|{v}" for v in how.values())
        keys = [f"k{tag}|{p}|{amp}{run}" for p in periods]
        known = {**self._load(), **self._memory}
        missing = sorted({p for p, k in zip(periods, keys) if k not in known})
        if missing:
            r = dynamic_stiffness(self.deck, missing, amp, axis=self.axis,
                                  elements_per_line=self.mesh, friction=self.friction,
                                  offset_m=self.offset, **how)
            new = {}
            for other in "xyz":
                c = r["cross"][other]
                t = "" if other == self.axis else other
                new.update({f"k{t}|{p}|{amp}{run}": [a, b] for p, a, b in
                            zip(missing, c["k_real_N_per_m"], c["k_imag_N_per_m"])})
            self._memory.update(new)
            self._store(new)
            known.update(new)
        return np.array([complex(sc.stiffness_to_model(known[k][0]),
                                 sc.stiffness_to_model(known[k][1])) for k in keys])

    def static(self, amplitude_full_m: float) -> float:
        """The restoring curve's secant over +-amplitude (full scale), model scale N/m."""
        from ..fem.analysis import restoring

        amp = _round(amplitude_full_m)
        key = f"s|{amp}"
        known = {**self._load(), **self._memory}
        if key not in known:
            mesh = {"elements_per_line": self.mesh} if self.mesh else {}
            r = restoring(str(self.deck), self.axis, [-amp, 0.0, amp], profiles=False,
                          start_m=self.offset, **mesh)
            i = "xyz".index(self.axis)
            f = [row[i] for row in r["force_N"]]
            known[key] = self._memory[key] = (f[0] - f[2]) / (2 * amp)
            self._store({key: known[key]})
        return self.scales.stiffness_to_model(known[key])


class LinearMooring:
    """A mooring of given stiffness and damping, model scale: K = k + i w c. For hand
    computed cases and for a lab that knows its mooring's stiffness."""

    def __init__(self, stiffness_n_per_m: float, damping_n_s_per_m: float = 0.0):
        self.k, self.c = stiffness_n_per_m, damping_n_s_per_m

    def dynamic(self, freqs_hz, amplitude_full_m: float) -> np.ndarray:
        w = 2 * np.pi * np.asarray(freqs_hz, float)
        return self.k + 1j * w * self.c

    def static(self, amplitude_full_m: float) -> float:
        return self.k
