"""The floater's and the drives' linear response to the scenario's sea, model scale.

The RTHMT loop of rthmt_mj.design.stability, forced: for each frequency of the forcing,

    X_c = (k_e X_e + F_ext) / Z,  Z = -m w^2 + i w c - A + B K H,  X_d = (Dx - Df K H) X_c,

A, B, Dx, Df the package's actuation identified on the twin (rthmt_mj.design.actuation: the
springs' force on the floater and each drive's position against the floater's motion and the
force the PLC holds), K(i w) the FEM's behind the loop's delay, here a pure delay
H = exp(-i w tau), tau = stability.effective_delay_s (the link and, where the floater is
tracked optically, the sensor). X_e is the environmental drive's position (the sine of C.7
or the force series, over k_e, its spring's stiffness; none on an axis without such a drive),
F_ext the water's surge force on the hull held at rest
(rthmt_mj.water.hydro: Morison inertia, drag on the water's velocity and the slow drift).
m is the floater's mass with its surge added mass; c the linear equivalent of the carriage's
Coulomb friction and of the hull's drag on its own velocity (describing functions: a sine's
4 F / (pi V) and (8 / 3 pi) rho/2 Cd A V, a Gaussian motion's sqrt(2/pi) F / sigma and
sqrt(8/pi) rho/2 Cd A sigma). K(i w) is taken at the response's own amplitude (full scale,
sqrt(2) x its standard deviation), found by fixed point.

The forcing is a time series over the scenario's duration (its start-up, ramps and seed as
the run has them); the response is its FFT through the transfer functions, zero-padded to
twice the length, so a start transient is in the peaks. Peaks are of that one realisation.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..loop.hand import decay_pulls
from ..rig.excitation import dof_input_series
from ..rig.limits import dof_name, stroke_limit
from ..rig.package import package_of
from .actuation import identify, on_grid
from .stability import environmental_spring_n_per_m, effective_delay_s
from ..scaling import for_scenario
from . import sensing

RESPONSE_STEP_S = 0.005  # model time; the fastest forcing (3 x the JONSWAP peak) has 100+
FIXED_POINT_ITERATIONS = 3  # K at the response's amplitude: each is a forced FEM run
DAMPING_ITERATIONS = 40  # the describing functions' fixed point (FFT only)
ENV_SINE_TWO_PI = 6.28  # EnvironmentalForcing.st's SIN(6.28 * t / fPeriod) [C.7]


@dataclass(frozen=True)
class Floater:
    mass_kg: float  # what moves along the axis, with the surge added mass
    added_mass_kg: float
    half_rho_cd_area_kg_per_m: float  # the hull's drag, 0 on the rail
    friction_kinetic_n: float
    hydro: object = None  # rthmt_mj.water.hydro.Hydrodynamics of a hull, else None
    yoke_mass_kg: float = 0.0  # a yoke that moves with the floater on this axis (2-DOF rig)

    @property
    def moving_mass_kg(self) -> float:
        """The rig's mass on the axis (the floater and its yoke, no added mass)."""
        return self.mass_kg - self.added_mass_kg


def yoke_mass_kg(s, axis: str) -> float:
    """The mass of the MJCF body the package names as the axis' yoke (rig.toml [[coupled]]
    yoke): it moves with the floater along that axis, as rthmt_mj.rig.Rig counts it."""
    pkg = package_of(s.rig)
    yokes = [c.yoke for c in pkg.coupled if c.axis == "xyz".index(axis) and c.yoke]
    if not yokes:
        return 0.0
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(pkg.model))
    return float(m.body_mass[m.body(yokes[0]).id])


def floater(s, axis: str = "x") -> Floater:
    if not package_of(s.rig).in_water:
        yoke = yoke_mass_kg(s, axis)
        return Floater(s.rig.carriage_mass_kg + yoke, 0.0, 0.0, s.rig.friction_kinetic_n,
                       yoke_mass_kg=yoke)
    from ..rig.model import RigModel

    hydro = RigModel(s.rig, water=s.water, scales=for_scenario(s), seed=s.seed).hydro
    mb = hydro.members
    drag = float(0.5 * hydro.rho * (mb.cd_x * mb.drag_area_x_m2).sum())
    return Floater(s.rig.carriage_mass_kg + hydro.added_mass_surge_kg,
                   hydro.added_mass_surge_kg, drag, s.rig.friction_kinetic_n, hydro)


@dataclass(frozen=True)
class Forcing:
    t_s: np.ndarray
    env_m: np.ndarray  # the environmental drive's wagon along the axis (drive_follows)
    env_set_m: np.ndarray  # its set point, as the PLC sends it and checks its limit
    force_n: np.ndarray  # the water's force on the floater held at rest
    floater_m: np.ndarray | None = None  # a prescribed floater path (a decay's hand)
    kind: str = "none"  # "sine" | "random" | "none": the describing function used


def forcing(s, fl: Floater, axis: str = "x") -> Forcing:
    """The scenario's forcing along ``axis`` on the response grid."""
    r = s.rthmt
    t = np.arange(0.0, s.duration_s, RESPONSE_STEP_S)
    env, force, path, kind = np.zeros_like(t), np.zeros_like(t), None, "none"
    on = t >= r.waves_s
    if r.waves == "sine":
        share = 1.0
        if s.kind == "rthmt_2dof":
            h = math.radians(r.wave_heading_deg)
            share = math.cos(h) if axis == "x" else math.sin(h)
        # no environmental drive on the axis: no sine
        amp = (r.wave_amplitude_counts * s.drive.position_bit_m * share
               if environmental_spring_n_per_m(s, coupled_dof(s, axis)) else 0.0)
        env = np.where(on, amp * np.sin(ENV_SINE_TWO_PI * (t - r.waves_s) / r.wave_period_s), 0.0)
        kind = "sine"
    elif r.waves == "series":
        from ..water.spectrum import irregular_force_series

        ts, f = irregular_force_series(s.duration_s, s.cycle_s, r.hs_full_m, r.tp_full_s,
                                       r.jonswap_gamma, r.env_force_amplitude_n, s.seed,
                                       scales=for_scenario(s))
        k_env = environmental_spring_n_per_m(s, coupled_dof(s, axis))
        env = np.where(on, np.interp(t, ts, f) / k_env, 0.0) if k_env else np.zeros_like(t)
        kind = "random"
    if fl.hydro is not None and s.water.waves != "none" and axis == "x":
        force = np.array([fl.hydro.surge_force_n(float(ti), 0.0, 0.0) for ti in t])
        kind = "sine" if s.water.waves == "regular" else "random"
    # the scenario's force inputs on the floater along this axis ([[rthmt.inputs]],
    # rthmt_mj/rig/excitation.py): a sine's describing function where they are all sines
    if s.rthmt.inputs:
        pkg = package_of(s.rig)
        dof = coupled_dof(s, axis)
        pushed = dof_input_series(s, pkg, t)[:, dof]
        if np.any(pushed):
            force = force + pushed
            if kind == "none":
                kinds = {c.kind for c in s.rthmt.inputs if c.dof == dof_name(pkg.coupled[dof])}
                kind = "sine" if kinds == {"sine"} else "random"
    set_point = env
    env = drive_follows(s, env)
    pull = decay_pulls(s, len(package_of(s.rig).coupled))[coupled_dof(s, axis)]
    if pull:
        start = r.run_s
        ramp = np.clip((t - start) / r.decay_pull_s, 0.0, 1.0)
        # the twin's hand's smooth step (loop/hand.py Hand), held from there on
        path = pull * (3 * ramp ** 2 - 2 * ramp ** 3)
    return Forcing(t, env, set_point, force, path, kind)


def drive_follows(s, set_point_m: np.ndarray) -> np.ndarray:
    """A drive's wagon under its set point (rthmt_mj.rig.drive): the set point limited to the
    tuning's velocity, then the position loop's first-order lag 1 / (1 + s / Kv) (the
    velocity loop inside it is taken as ideal). A series' first value jumps the set point
    from rest; the wagon runs there at the velocity limit."""
    kv, vlim = s.drive.resolved()
    step = vlim * RESPONSE_STEP_S
    a = 1.0 - math.exp(-kv * RESPONSE_STEP_S)
    out = np.empty_like(set_point_m)
    ref = x = 0.0
    for i, target in enumerate(set_point_m):
        ref += min(max(target - ref, -step), step)
        x += a * (ref - x)
        out[i] = x
    return out


@dataclass
class Response:
    t_s: np.ndarray
    floater_m: np.ndarray
    drives_m: list  # every drive's position, in the package's order (None: not on this axis)
    env_drive_m: np.ndarray
    env_set_m: np.ndarray
    mooring_force_n: np.ndarray  # the FEM's force at rig scale, -K x_c
    freqs_hz: np.ndarray  # where K was taken
    k_n_per_m: np.ndarray
    amplitude_full_m: float
    damping_n_s_per_m: float
    # the axis' first mooring drive's position (zeros: it has none)
    mooring_drive_m: np.ndarray | None = None

    def derivative(self, x: np.ndarray, order: int) -> np.ndarray:
        """d^order x / dt^order by central differences (in time: the series' ends are not
        periodic, an FFT derivative would ring there)."""
        for _ in range(order):
            x = np.gradient(x, RESPONSE_STEP_S)
        return x


def _band(fo: Forcing, fl: Floater, k_static: float, points: int, scales) -> np.ndarray:
    """Model-scale frequencies that carry the forcing (1-99 % of its energy), reaching down
    to the floater's natural frequency, inside the FEM's 0.05-1000 s full scale. A decay's
    hand (a prescribed path, no other forcing) is carried by its velocity's frequencies: the
    lines' drag and inertia answer the pull's speed, not the floater's natural frequency
    (a soft spring's, far below the pull's)."""
    u = fo.env_m + fo.force_n
    if fo.floater_m is not None and not np.any(u):
        u = np.gradient(fo.floater_m, RESPONSE_STEP_S)
    spec = np.abs(np.fft.rfft(u - u.mean())) ** 2
    f = np.fft.rfftfreq(len(u), RESPONSE_STEP_S)
    lo_cap = 1.0 / scales.time_to_model(900.0)
    hi_cap = 1.0 / scales.time_to_model(0.06)
    fn = math.sqrt(max(k_static, 1e-9) / fl.mass_kg) / (2 * math.pi)
    if spec.sum() <= 0:
        return np.array([min(max(fn, lo_cap), hi_cap)])
    c = np.cumsum(spec) / spec.sum()
    lo = f[min(np.searchsorted(c, 0.01), len(f) - 1)]
    hi = f[min(np.searchsorted(c, 0.99), len(f) - 1)]
    lo = min(max(lo, 1e-9), fn / 1.5) if fo.kind == "random" else max(lo, 1e-9)
    lo, hi = max(lo, lo_cap), min(max(hi, lo), hi_cap)
    if hi / lo < 1.05 or fo.kind == "sine":
        peak = f[1:][np.argmax(spec[1:])]
        return np.array([min(max(peak, lo_cap), hi_cap)])
    return np.geomspace(lo, hi, points)


def _on_grid(w: np.ndarray, grid_hz: np.ndarray, K: np.ndarray, k_static: float) -> np.ndarray:
    """K on the FFT's frequencies: magnitude and unwrapped phase interpolated in log f over
    the grid, from the static stiffness at w = 0 to the grid's first point, held above."""
    f = w / (2 * math.pi)
    if len(grid_hz) == 1:
        out = np.full(len(f), K[0], complex)
    else:
        lf = np.log(grid_hz)
        x = np.log(np.clip(f, grid_hz[0], grid_hz[-1]))
        out = np.exp(np.interp(x, lf, np.log(np.abs(K)))
                     + 1j * np.interp(x, lf, np.unwrap(np.angle(K))))
    below = f < grid_hz[0]
    a = f[below] / grid_hz[0]
    out[below] = (1 - a) * k_static + a * K[0]
    return out


def _dynamic(mooring, grid: np.ndarray, amp: float, vamp: float | None, sc) -> np.ndarray:
    """K(i w) on ``grid``, each frequency at the motion's amplitude there: the displacement
    amplitude ``amp`` (full scale) or, for a random motion whose velocity amplitude ``vamp``
    (model m/s) is known, vamp / w where that is smaller. The lines' drag and damping follow
    the fairlead's velocity, which the wave-frequency motion sets; taken at the slow drift's
    metres at the wave frequencies they damp as the twin's lines do not (rthmt_in_water:
    K at 1 Hz on the rig 3.5 + 151i N/m at 3.5 m full scale; the twin's wave-band motion is
    0.6 m)."""
    if vamp is None:
        return mooring.dynamic(grid, amp)
    amps = [min(amp, max(sc.length_to_full(vamp / (2 * math.pi * f)), 0.01)) for f in grid]
    return np.array([complex(mooring.dynamic([f], a)[0]) for f, a in zip(grid, amps)])


def _equivalent_damping(fl: Floater, kind: str, sigma_v: float) -> float:
    """c of the carriage's Coulomb friction and the hull's drag for a motion of velocity
    standard deviation ``sigma_v``: a sine's or a Gaussian's describing function."""
    if sigma_v <= 0:
        return 0.0
    if kind == "sine":
        V = math.sqrt(2) * sigma_v
        return (4 * fl.friction_kinetic_n / (math.pi * V)
                + 8 / (3 * math.pi) * fl.half_rho_cd_area_kg_per_m * V)
    return (math.sqrt(2 / math.pi) * fl.friction_kinetic_n / sigma_v
            + math.sqrt(8 / math.pi) * fl.half_rho_cd_area_kg_per_m * sigma_v)


def held_padding(x: np.ndarray, N: int) -> np.ndarray:
    """``x`` padded to ``N`` samples for the FFT by a half cosine from its last value to its
    first: a path held at its end (a hand's pull) must not wrap back to its start as a step,
    whose response (the drives' speed, force) would be the padding's, not the path's."""
    n = len(x)
    tau = np.linspace(0.0, 1.0, N - n + 2)[1:-1]
    tail = x[0] + (x[-1] - x[0]) * 0.5 * (1 + np.cos(math.pi * tau))
    return np.concatenate([x, tail])


def coupled_dof(s, axis: str) -> int:
    """The place of FEM axis ``axis`` ("x", "y", "z") among the package's coupled DOFs."""
    return [c.axis for c in package_of(s.rig).coupled].index("xyz".index(axis))


def respond(s, fl: Floater, fo: Forcing, mooring, points: int = 8,
            amplitude_full_m: float | None = None, axis: str = "x") -> Response:
    """The linear response to ``fo`` with ``mooring`` (design.mooring's FemMooring or
    LinearMooring) taken at the response's amplitude."""
    sc = for_scenario(s)
    dof = coupled_dof(s, axis)
    k_env = environmental_spring_n_per_m(s, dof)
    n = len(fo.t_s)
    N = 2 * n
    w = 2 * math.pi * np.fft.rfftfreq(N, RESPONSE_STEP_S)
    w[0] = 1e-6  # the PI's 1 / s: its limit, not its pole
    H = np.exp(-1j * w * effective_delay_s(s))
    act = on_grid(identify(s, dof), w / (2 * math.pi))
    A, B = act["A"], act["B"]
    U = np.fft.rfft(k_env * fo.env_m + fo.force_n, N)
    prescribed = fo.floater_m is not None and not np.any(fo.env_m) and not np.any(fo.force_n)
    amp = amplitude_full_m
    if amp is None:  # first guess: the static response
        peak = (np.max(np.abs(fo.floater_m)) if prescribed else
                np.max(np.abs(k_env * fo.env_m + fo.force_n)) / max(mooring.static(1.0), 1e-9))
        amp = max(sc.length_to_full(peak) / math.sqrt(2), 0.01)
    # beyond the axis' stroke limit the floater line fails anyway (rthmt_mj/rig/limits.py)
    cap = sc.length_to_full(stroke_limit(s, package_of(s.rig), dof)[0])
    amp = min(amp, cap)
    after = fo.t_s >= s.rthmt.run_s
    if not after.any():  # the drive never follows (a pull-out): the whole run
        after = np.ones(n, bool)
    c = 0.0
    vamp = None  # the floater's velocity amplitude (model m/s), once the response gives it
    for _ in range(FIXED_POINT_ITERATIONS if amplitude_full_m is None else 1):
        used = amp
        k_static = mooring.static(amp)
        grid = _band(fo, fl, k_static, points, sc)
        Kg = _dynamic(mooring, grid, amp, vamp, sc)
        K = _on_grid(w, grid, Kg, k_static)
        restoring = B * K * H - A  # the actuation's and the FEM's force on the floater, -/x
        if prescribed:
            Xc = np.fft.rfft(held_padding(fo.floater_m, N))
            xc = np.fft.irfft(Xc, N)[:n]
            new_amp = max(sc.length_to_full(float(np.max(np.abs(fo.floater_m)))), 0.01)
        else:
            for _ in range(DAMPING_ITERATIONS):  # the damping's describing function, at this K
                Xc = U / (-fl.mass_kg * w ** 2 + 1j * w * c + restoring)
                v = np.fft.irfft(Xc * 1j * w, N)[:n][after]
                c_new = _equivalent_damping(fl, fo.kind, float(np.std(v)) if len(v) else 0.0)
                if abs(c_new - c) <= 0.01 * max(c, 1e-9):
                    break
                c = 0.5 * (c + c_new) if c else c_new
            xc = np.fft.irfft(Xc, N)[:n]
            new_amp = min(max(sc.length_to_full(math.sqrt(2) * float(np.std(xc[after]))), 0.01),
                          cap)
            new_vamp = math.sqrt(2) * float(np.std(v)) if len(v) else None
            settled = vamp is not None and new_vamp is not None and (
                abs(new_vamp - vamp) < 0.05 * vamp)
            vamp = new_vamp if fo.kind == "random" else None
            if not settled and fo.kind == "random":
                amp = new_amp
                continue
        if abs(new_amp - amp) < 0.05 * amp:
            amp = new_amp
            break
        amp = new_amp
    pkg = package_of(s.rig)
    drives = []
    for i, d in enumerate(pkg.drives):
        if d.axis != pkg.coupled[dof].axis:
            drives.append(None)
            continue
        x = np.fft.irfft(Xc * (act["Dx"][i] - act["Df"][i] * K * H), N)[:n]
        drives.append(x + fo.env_m if d.role == "environmental" else x)
    # a held path's spectrum is its held padding's (Xc), not its zero padding's: that steps
    # back to the start, whose high-frequency answer (the lines' inertia) is not the pull's
    force = mooring_force(s, fo.t_s, xc, w, grid, Kg, k_static, mooring, sc,
                          Xc if prescribed else None)
    moor = next((x for x, d in zip(drives, pkg.drives) if x is not None and d.role == "mooring"),
                np.zeros_like(xc))
    return Response(fo.t_s, xc, drives, fo.env_m, fo.env_set_m, force, grid, Kg, used, c, moor)


def mooring_force(s, t_s, xc, w, grid, Kg, k_static, mooring, sc, Xc=None) -> np.ndarray:
    """The FEM's force at rig scale: -K x_c for the floater's own motion (K on the forcing
    band) and, for a tracked floater, -K r for the tracker's ripple and noise r in the surge
    the PLC sends (design.sensing), K also at the frame rate's harmonics, taken at the
    ripple's own amplitude. ``Xc``: x_c's spectrum on the FFT's N points (None: x_c padded
    with zeros)."""
    N = 2 * (len(w) - 1)
    n = len(t_s)
    X = np.fft.rfft(xc, N) if Xc is None else Xc
    force = np.fft.irfft(-X * _on_grid(w, grid, Kg, k_static), N)[:n]
    if not sensing.tracked(s):
        return force
    hf = sensing.ripple_freqs_hz(s, 1.0 / sc.time_to_model(0.06))
    hf = hf[hf > grid[-1] * 1.5]
    r = sensing.ripple_m(s, t_s, xc)
    if not len(hf) or not np.any(r):
        return force
    amp = max(sc.length_to_full(math.sqrt(2) * float(np.std(r))), 1e-3)
    K = _on_grid(w, np.concatenate([grid, hf]), np.concatenate([Kg, mooring.dynamic(hf, amp)]),
                 k_static)
    return force + np.fft.irfft(-np.fft.rfft(r, N) * K, N)[:n]
