"""A linear model of the RTHMT loop of ANY rig package, and its stability boundary (critical
floater mass).

Model scale, small motions about the rest state, s = i w, along one coupled DOF:

* the actuation (the package's PLC, drives, springs, sensors) as identified on the twin
  itself (rthmt_mj.design.actuation): the force of the springs on the floater
  F_s = A(i w) x + B(i w) F_h, F_h the force the PLC holds from the link;
* FEM and link: F_h = -K(i w) H(i w) x. K is the lines' dynamic stiffness
  (rthmt_mj.fem.stiffness, k_real + i k_imag, full scale, converted by rthmt_mj.scaling),
  H the link chain measured on the link model itself (link_response: the surge one cycle old,
  sampled every link step, extrapolated over the FEM sub-steps, published, delayed, held by
  the PLC);
* the floater: -m w^2 x = F_s - i w c_f x, c_f its friction's equivalent damping (below).

So a root sits at s = i w for the mass m(w) = [i w c_f - A(w) + B(w) K(w) H(w)] / w^2; where
m(w) is real and positive a pair of roots crosses the imaginary axis. The critical mass is the
largest such mass: lighter floaters are unstable (thesis 8.1.2's transient instability).
Above it the loop is as it is for a very heavy floater, whose slow mode is stable when the
loop's damping Im[i w c_f - A + B K H] / w is positive at low frequency (at the band's lowest,
0.5 Hz): where it is negative no mass is stable and the critical mass is infinite.

Friction's equivalent damping: a small oscillation on top of the floater's wave motion
(velocity amplitude V0) sees the Coulomb force switch only where the wave velocity crosses
zero, twice a wave period: c_f = 2 F_k / (pi V0) (dual-input describing function). V0 is
this model's response to the environmental sine (the floater's mass, its friction's
single-input describing function, the actuation's A and B and K at the wave period at the
floater's own amplitude: metres at full scale, where the lines' drag and the seabed friction
make K far more damped than at 0.1 m), or ``friction_velocity_m_per_s`` if given; no waves:
the single-input 4 F_k / (pi U) at U = ``friction_velocity_m_per_s`` (default 0.05 m/s
[assumption]). The critical mass is solved with the damping of its own wave motion (V0
depends on the mass).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..scaling import for_scenario
from ..loop.hybrid import deck_path
from ..link.model import Link

# the loop's band, model scale: 100 frequencies, 3.8 % apart (a coarser grid interpolated
# across the lines' resonances moved the crossings: 36 points gave crossings that 100 do not)
DEFAULT_FREQS_HZ = tuple(np.round(np.geomspace(0.5, 20.0, 100), 5))
# full-scale amplitudes at which K at the wave period is tabulated: the carriage's wave motion
# (0.19 m on the rig with the C.7 sine, 5.7 m full scale) up to the 0.4 m software limit
WAVE_AMPLITUDES_FULL_M = (0.1, 3.0, 6.0, 9.0, 13.0)
# K(i w) below SMALL_AMPLITUDE_FULL_M measured after K_SETTLE_PERIODS, over K_MEASURE_PERIODS
# of the forced motion (after the FEM's own 3 ramp periods; above it dynamic_stiffness's 1 + 3):
# at a small amplitude the lines are barely damped and their start transient rings into a
# short fit [measured on the 2-line deck, 0.5 Hz model: at 0.003 m full scale 1 + 3 periods
# gave k_imag -49 N/m, which no passive mooring has, 6 + 6 gave +0.5 N/m; at 0.1 m, 2.5-4.5 Hz,
# 1 + 3, 6 + 6 and 12 + 12 periods agree within 6 %]
SMALL_AMPLITUDE_FULL_M = 0.05
K_SETTLE_PERIODS = 6
K_MEASURE_PERIODS = 6


def k_periods(amplitude_full_m: float) -> dict:
    """dynamic_stiffness's settle and measure periods for K at ``amplitude_full_m``."""
    if amplitude_full_m < SMALL_AMPLITUDE_FULL_M:
        return {"settle_periods": K_SETTLE_PERIODS, "measure_periods": K_MEASURE_PERIODS}
    return {}


def _first_harmonic(t: np.ndarray, y: np.ndarray, w: float) -> complex:
    """a + i b for y ~ a sin(wt) + b cos(wt) + c (least squares): for an input sin(wt) =
    Im e^{iwt}, the response's complex gain, a sin + b cos = Im[(a + i b) e^{iwt}]."""
    basis = np.column_stack([np.sin(w * t), np.cos(w * t), np.ones(len(t))])
    a, b, _ = np.linalg.lstsq(basis, y, rcond=None)[0]
    return complex(a, b)


def _held_through_link(cfg, dt: float, t: np.ndarray, x: np.ndarray, seed: int,
                       force0: float, forces) -> np.ndarray:
    """The force the PLC holds at each scan when HybridRun's exchange drives the surge ``x``
    (one value per scan) through the link model: every link step MAIN sends the surge of a
    cycle ago and its backward-difference velocity, ``forces(xs, v)`` gives the sub-steps'
    forces, each published at its sub-step's end and delivered with the link's delays."""
    link_cycles = int(round(cfg.step_s / dt))
    h = cfg.step_s / cfg.substeps
    link = Link(cfg, dt, np.random.default_rng(seed))
    link.reset(force0)
    held = np.empty(len(t))
    prev = 0.0
    for k in range(len(t)):
        held[k] = link.deliver(k)[0]
        if k % link_cycles == 0:
            xs = x[k - 1] if k else 0.0  # the surge MAIN sends is a cycle old
            v = (xs - prev) / cfg.step_s
            prev = xs
            for j, force in enumerate(forces(xs, v)):
                link.publish(force, t[k] + (j + 1) * h)
    return held


def _delivery_schedule(cfg, dt: float, n: int, seed: int) -> np.ndarray:
    """Which publication the PLC holds at each of ``n`` scans when every link step publishes
    ``cfg.substeps`` values (numbered 0, 1, ... in order; -1: none arrived yet; NaN: the link's
    "nan" fault). The link's delays (latency, jitter, drops, late values, faults) depend on
    the send times and the random draws, never on the values: one schedule serves every
    surge path on the same scan grid, and the first m scans of it any shorter run."""
    link_cycles = int(round(cfg.step_s / dt))
    h = cfg.step_s / cfg.substeps
    link = Link(cfg, dt, np.random.default_rng(seed))
    link.reset(-1.0)
    held = np.empty(n)
    number = 0
    for k in range(n):
        held[k] = link.deliver(k)[0]
        if k % link_cycles == 0:
            t_k = k * dt
            for j in range(cfg.substeps):
                link.publish(float(number), t_k + (j + 1) * h)
                number += 1
    return held


def link_response(s, freqs_hz, latency_s: float | None = None, periods: int = 12,
                  seed: int = 0) -> np.ndarray:
    """H(i w): the force the PLC holds at each scan over the carriage position at that scan,
    for a FEM that returns its coupled point's position (K = 1), first harmonic, through
    the run's link model (latency, jitter, step, sub-steps) and the exchange of HybridRun
    (_held_through_link's, value for value: the link's delivery schedule is computed once,
    _delivery_schedule, and each frequency's sub-step positions looked up in it)."""
    cfg = s.link if latency_s is None else dataclasses.replace(s.link, latency_s=latency_s)
    dt = s.cycle_s
    h = cfg.step_s / cfg.substeps
    link_cycles = int(round(cfg.step_s / dt))
    lengths = [max(int(periods / f / dt), 4000) for f in freqs_hz]
    schedule = _delivery_schedule(cfg, dt, max(lengths, default=0), seed)
    out = []
    for f, n in zip(freqs_hz, lengths):
        w = 2 * math.pi * f
        t = np.arange(n) * dt
        x = np.sin(w * t)
        ks = np.arange(0, n, link_cycles)
        xs = np.where(ks > 0, x[ks - 1], 0.0)  # the surge MAIN sends is a cycle old
        v = (xs - np.concatenate(([0.0], xs[:-1]))) / cfg.step_s
        # K = 1: each sub-step's force is its extrapolated position, as the exchange's
        values = np.column_stack([xs + v * (j + 1) * h for j in range(cfg.substeps)]).ravel()
        index = schedule[:n]
        held = np.full(n, np.nan)
        ok = ~np.isnan(index)
        held[ok & (index < 0)] = 0.0  # the link's reset value: no force yet
        got = ok & (index >= 0)
        held[got] = values[index[got].astype(np.int64)]
        keep = t > 0.25 * t[-1]
        out.append(_first_harmonic(t[keep], held[keep], w))
    return np.array(out)


def fem_stiffness(s, freqs_hz=DEFAULT_FREQS_HZ, amplitude_full_m: float = 0.1,
                  elements_per_line: int | None = None) -> dict:
    """K(i w) of the scenario's deck at model-scale frequencies, model scale (N/m), from
    rthmt_mj.fem.stiffness.dynamic_stiffness (full scale). With the sine waves also K at the
    wave period over WAVE_AMPLITUDES_FULL_M (``k_wave_table``): the carriage's wave motion is
    metres at full scale, where the lines' drag and the seabed friction make K complex and
    stiffer than at 0.1 m (wave_velocity_m_per_s solves for the amplitude with it)."""
    from ..fem.stiffness import dynamic_stiffness

    sc = for_scenario(s)
    freqs = [float(f) for f in freqs_hz]
    periods = [sc.time_to_full(1.0 / f) for f in freqs]
    deck = deck_path(s)
    mesh = elements_per_line or s.fem.elements_per_line or None
    r = dynamic_stiffness(deck, periods, amplitude_full_m, axis="x", elements_per_line=mesh,
                          friction=s.fem.seabed_friction, **k_periods(amplitude_full_m))
    out = {"freqs_hz": freqs, "amplitude_full_m": amplitude_full_m,
           "k_real_n_per_m": [sc.stiffness_to_model(v) for v in r["k_real_N_per_m"]],
           "k_imag_n_per_m": [sc.stiffness_to_model(v) for v in r["k_imag_N_per_m"]]}
    if s.rthmt.waves == "sine":  # K at the wave period: the friction's damping needs it
        wave_full_s = sc.time_to_full(s.rthmt.wave_period_s)
        kr, ki = [], []
        for a in WAVE_AMPLITUDES_FULL_M:
            rw = dynamic_stiffness(deck, [wave_full_s], a, axis="x", elements_per_line=mesh,
                                   friction=s.fem.seabed_friction, **k_periods(a))
            kr.append(sc.stiffness_to_model(rw["k_real_N_per_m"][0]))
            ki.append(sc.stiffness_to_model(rw["k_imag_N_per_m"][0]))
        out["k_wave_table"] = {"amplitude_full_m": list(WAVE_AMPLITUDES_FULL_M),
                               "k_real_n_per_m": kr, "k_imag_n_per_m": ki}
        v0 = wave_velocity_m_per_s(s, out)
        if v0 is not None:
            out["k_wave_n_per_m"] = list(_k_wave(s, out, v0 * s.rthmt.wave_period_s / (2 * math.pi)))
            out["wave_velocity_m_per_s"] = v0
    return out


def _k_wave(s, model: dict, amplitude_m: float) -> tuple[float, float]:
    """K at the wave period (model scale) for a carriage amplitude ``amplitude_m`` (model
    scale), interpolated in the amplitude table (held at its ends)."""
    tab = model["k_wave_table"]
    a_full = for_scenario(s).length_to_full(amplitude_m)
    return (float(np.interp(a_full, tab["amplitude_full_m"], tab["k_real_n_per_m"])),
            float(np.interp(a_full, tab["amplitude_full_m"], tab["k_imag_n_per_m"])))


def effective_delay_s(s, latency_s: float | None = None) -> float:
    """The link's delay, plus the surge sensor's when it is optical tracking (its frame
    latency, frame hold and filter, rthmt_mj/loop/tracking.py)."""
    from ..loop.tracking import sensor_delay_s

    latency = s.link.latency_s if latency_s is None else latency_s
    return latency + 0.5 * s.link.step_s / s.link.substeps + s.cycle_s + sensor_delay_s(s)


def actuation(s, freqs_hz, dof: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of scenario ``s``'s rig along coupled DOF ``dof`` at ``freqs_hz`` (identified on
    the twin: rthmt_mj.design.actuation)."""
    from .actuation import identify, on_grid

    g = on_grid(identify(s, dof), freqs_hz)
    return g["A"], g["B"]


def mass_at(w: np.ndarray, A: np.ndarray, B: np.ndarray, K: np.ndarray, H: np.ndarray,
            friction_damping_n_s_per_m: float = 0.0) -> np.ndarray:
    """m(w) (complex): the floater mass that puts a root of the loop at s = i w."""
    return (friction_damping_n_s_per_m * 1j * w - A + B * K * H) / w ** 2


def scenario_value(s, key: str):
    """A scenario key's value (rthmt_mj.loop.plc_setup.scenario_value)."""
    from ..loop.plc_setup import scenario_value as value

    return value(s, key)


def environmental_spring_n_per_m(s, dof: int = 0) -> float:
    """The stiffness of the environmental drive's spring along coupled DOF ``dof`` (the first
    such drive's; 0: the rig has none on that axis)."""
    from ..rig.package import package_of
    from ..rig.springs import environmental_stiffness_n_per_m, springs_of

    pkg = package_of(s.rig)
    return environmental_stiffness_n_per_m(pkg, springs_of(pkg, s.rig), pkg.coupled[dof].axis)


def environmental_force_n(s, dof: int = 0) -> float:
    """The environmental sine's force amplitude on the floater along coupled DOF ``dof``:
    its drive's spring's stiffness times the sine's stroke (0: the rig has no such drive)."""
    return environmental_spring_n_per_m(s, dof) * s.rthmt.wave_amplitude_counts * s.drive.position_bit_m


def wave_velocity_m_per_s(s, model: dict, mass_kg: float | None = None,
                          dof: int = 0) -> float | None:
    """The carriage's velocity amplitude V0 under the environmental sine: the environmental
    spring's k1 a_e against the FEM's K at the wave period, the mass and the friction's
    single-input describing function 4 F_k / (pi V0), solved for V0 by fixed point (the
    mooring drive makes the springs' mooring share the FEM's force at the wave period). K is
    taken at the carriage's own amplitude V0 / w (``k_wave_table``): at 0.1 m full scale the
    deck's K gives 0.52 m on the rig where the twin's carriage moves 0.19 m, since at metres of
    full-scale motion the lines' drag and friction add a large k_imag (measured on the 2-line
    deck at T = 29 s: 57 + 1.3i N/m at 0.1 m, 60 + 69i N/m at 6.5 m)."""
    if s.rthmt.waves != "sine" or not ("k_wave_table" in model or "k_wave_n_per_m" in model):
        return None
    w = 2 * math.pi / s.rthmt.wave_period_s
    m = s.rig.carriage_mass_kg if mass_kg is None else mass_kg
    force = environmental_force_n(s, dof)
    if force == 0.0:
        return None
    A, B = actuation(s, [1.0 / s.rthmt.wave_period_s], dof)
    A, B = complex(A[0]), complex(B[0])

    def k_at(v):
        if "k_wave_table" in model:
            kr, ki = _k_wave(s, model, v / w)
        else:  # a K at one amplitude only
            kr, ki = model["k_wave_n_per_m"]
        return complex(kr, ki)

    # the actuation makes the springs' mooring share B K at the wave period (the wave's
    # period is far above the link's delay: H = 1 there)
    v = w * force / max(abs(B * k_at(0.0) - A - m * w * w), 1e-9)
    for _ in range(200):
        c = 4 * s.rig.friction_kinetic_n / (math.pi * v) if v > 0 else 0.0
        v_new = w * force / abs(B * k_at(v) - A - m * w * w + 1j * w * c)
        if abs(v_new - v) < 1e-7:
            break
        v = 0.5 * (v + v_new)
    return v


def friction_damping(s, model: dict, velocity_m_per_s: float | None = None,
                     mass_kg: float | None = None, dof: int = 0) -> float:
    """The carriage friction's equivalent damping (N s/m) for a small oscillation on the
    wave motion of a carriage of ``mass_kg`` (default: the scenario's)."""
    fk = s.rig.friction_kinetic_n
    if fk <= 0:
        return 0.0
    v0 = (wave_velocity_m_per_s(s, model, mass_kg, dof) if velocity_m_per_s is None
          else velocity_m_per_s)
    if v0:
        return 2 * fk / (math.pi * v0)
    return 4 * fk / (math.pi * 0.05)


def critical_mass(s, model: dict, latency_s: float | None = None, friction: bool = True,
                  friction_velocity_m_per_s: float | None = None,
                  link: np.ndarray | None = None, n_fine: int = 4000, dof: int = 0) -> float:
    """The largest carriage mass (kg) at which the linear model has a root on the imaginary
    axis: lighter carriages are unstable. ``model``: fem_stiffness's dict (any K(i w) on a
    frequency grid, model scale)."""
    f = np.asarray(model["freqs_hz"], float)
    K = np.asarray(model["k_real_n_per_m"]) + 1j * np.asarray(model["k_imag_n_per_m"])
    H = link_response(s, f, latency_s) if link is None else link
    # K and H on a fine grid: magnitude and unwrapped phase interpolated in log frequency
    ff = np.geomspace(f[0], f[-1], n_fine)

    def fine(z):
        lf = np.log(f)
        mag = np.interp(np.log(ff), lf, np.log(np.abs(z)))
        ph = np.interp(np.log(ff), lf, np.unwrap(np.angle(z)))
        return np.exp(mag + 1j * ph)

    w, Kf, Hf = 2 * math.pi * ff, fine(K), fine(H)
    A, B = actuation(s, ff, dof)

    def boundary(c_f):
        m = mass_at(w, A, B, Kf, Hf, c_f)
        im = m.imag
        if im[0] < 0:
            # negative damping at the band's lowest frequency: the slow mode of a heavy
            # floater grows (the delay's phase beats the actuation's and the lines' damping),
            # so no mass above the crossings is stable
            return math.inf
        masses = [0.0]
        for i in np.flatnonzero(np.sign(im[:-1]) != np.sign(im[1:])):
            frac = im[i] / (im[i] - im[i + 1])
            re = m.real[i] + frac * (m.real[i + 1] - m.real[i])
            if re > 0:
                masses.append(float(re))
        return max(masses)

    if not friction:
        return boundary(0.0)
    # the friction's damping depends on the wave velocity, which depends on the mass: the
    # boundary is the mass whose own wave motion gives the damping that puts it there
    mass = s.rig.carriage_mass_kg
    for _ in range(30):
        new = boundary(friction_damping(s, model, friction_velocity_m_per_s, mass or None, dof))
        if abs(new - mass) < 1e-3:
            break
        mass = new
    return new


def loop_fem_response(s, freqs_hz, latency_s: float | None = None,
                      amplitude_full_m: float = 0.1, periods: int = 8, seed: int = 0) -> np.ndarray:
    """-K_loop(i w) H(i w) measured as one: the run's FEM (fem_system) behind the run's link
    model, driven through HybridRun's exchange (the surge sampled every link step, its
    backward-difference velocity, the sub-steps extrapolated, each force published, delayed,
    held by the PLC), against the carriage position at the scan. Model scale (N/m); the
    force is F = -(K H) x to the first harmonic. Unlike K(i w) H(i w) it keeps what the
    FEM does with the sampled path's velocity (its line damping sees the backward
    difference, half a link step late)."""
    from ..fem.system import translate
    from ..loop.hybrid import fem_system

    cfg = s.link if latency_s is None else dataclasses.replace(s.link, latency_s=latency_s)
    sc = for_scenario(s)
    dt = s.cycle_s
    h_full = sc.time_to_full(cfg.step_s / cfg.substeps)
    fem = fem_system(s)
    x0 = fem.coupled_x0.reshape(-1, 3).copy()
    amp = sc.length_to_model(amplitude_full_m)
    clock = {"t_fem": 0.0}

    def fem_forces(xs, v):  # the sub-steps of one exchange, full scale in, model scale out
        xf, vf = sc.length_to_full(xs), sc.velocity_to_full(v)
        for j in range(cfg.substeps):
            c, vel = translate(x0, xf + vf * j * h_full, vf)
            force = fem.step(c.ravel(), vel.ravel(), clock["t_fem"], h_full).reshape(-1, 3)
            clock["t_fem"] += h_full
            yield sc.force_to_model(float(force[:, 0].sum()))

    out = []
    for f in freqs_hz:
        n = int(max(periods / f, 1.0) / dt)
        f0 = sc.force_to_model(float(fem.initialize(x0.ravel()).reshape(-1, 3)[:, 0].sum()))
        clock["t_fem"] = 0.0
        w = 2 * math.pi * f
        t = np.arange(n) * dt
        ramp = np.clip(t * f / 2.0, 0.0, 1.0)  # two periods of ramp
        held = _held_through_link(cfg, dt, t, amp * ramp * np.sin(w * t), seed, f0, fem_forces)
        keep = t > 3.0 / f
        out.append(-_first_harmonic(t[keep], held[keep], w) / amp)
    return np.array(out)
