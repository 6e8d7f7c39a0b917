"""`rthmt design SCENARIO`: what a lab must know before it builds anything. Each line: the
quantity, the number, the limit, pass / warn / fail (docs/explanation/design-check.md).

RTHMT kinds (rthmt, rthmt_2dof, stability_map, pullout): the springs against the mooring's
stiffness (thesis 8.3), the strokes of the floater, of both drives and of both springs in the
scenario's sea (design.response), the carriage friction against the mooring force, the
drives' peak force, speed and I2t, the critical mass and the delay margin of the stability
model (rthmt_mj.design.stability) with the loop's delay (the link and the optical sensor).
The dry rig's own tests (decay, friction, drive): their prescribed strokes and forces.
"""
from __future__ import annotations

import math
import dataclasses
from dataclasses import asdict, dataclass

import numpy as np

from . import stability, stability_2dof as stability_coupled
from ..loop.tracking import sensor_delay_s
from ..scaling import for_scenario
from .mooring import FemMooring
from .response import Floater, floater, forcing, respond
from ..rig.limits import stroke_limit, stroke_limit_of_axis
from ..rig.package import package_of
from ..rig.springs import drive_limit, net_stiffness_n_per_m, springs_of

PASS, WARN, FAIL = "pass", "warn", "fail"
ORDER = {PASS: 0, WARN: 1, FAIL: 2}
LOOP_KINDS = ("rthmt", "rthmt_2dof", "stability_map", "pullout")
MAX_EXTRA_DELAY_S = 0.5  # the delay margin's search bound
# its scan's step [choice: 2 ms, a 25th of the loop's period at 20 Hz, the band's top]
DELAY_SCAN_S = 0.002


@dataclass(frozen=True)
class Line:
    quantity: str
    value: float
    unit: str
    limit: str
    status: str
    note: str = ""
    key: str = ""  # the scenario key the limit comes from


def upper(value: float, limit: float, warn_fraction: float) -> str:
    """pass below ``warn_fraction`` of the limit, warn up to it, fail beyond."""
    if not math.isfinite(value) or value > limit:
        return FAIL
    return WARN if value > warn_fraction * limit else PASS


def worst(lines) -> str:
    return max((ln.status for ln in lines), key=ORDER.get, default=PASS)


# ---------------------------------------------------------------------------- lines
def stiffness_line(s, k_static: float, k_wave: complex | None, axis: str) -> Line | None:
    """The springs a position drive acts through against the mooring (thesis 8.3); None on an
    axis without such springs (a forcer on a load link: the force is asked, not made by a
    spring's stretch)."""
    d = s.design
    pkg = package_of(s.rig)
    ks = net_stiffness_n_per_m(pkg, springs_of(pkg, s.rig), "xyz".index(axis_letter(axis)),
                               springs_only=True)
    if ks == 0:
        return None
    ratio = ks / k_static if k_static > 0 else math.inf
    spread = max(ratio, 1 / ratio) if ratio > 0 else math.inf
    status = FAIL if spread > d.stiffness_ratio_fail else WARN if spread > d.stiffness_ratio_warn else PASS
    what = "the drive softens the springs" if ratio > 1 else "the drive stiffens the springs"
    wave = f", |K| at the forcing {abs(k_wave):.3g} N/m" if k_wave is not None else ""
    return Line(f"springs / mooring stiffness{axis}", ratio, "",
                f"1/{d.stiffness_ratio_warn:g}..{d.stiffness_ratio_warn:g} pass, "
                f"1/{d.stiffness_ratio_fail:g}..{d.stiffness_ratio_fail:g} warn", status,
                f"springs {ks:.4g} N/m, mooring {k_static:.4g} N/m static at rig scale{wave}: "
                f"{what} (thesis 8.3)", "design.stiffness_ratio_warn")


def axis_letter(tag: str) -> str:
    """The FEM axis of a line's tag ("" x, " (surge)" x, " (sway)" y)."""
    return "y" if "sway" in tag else "z" if "heave" in tag else "x"


def stroke_line(s, name: str, peak: float, limit: float, key: str, note: str = "") -> Line:
    return Line(name, peak, "m", f"{limit:g} m ({key})",
                upper(peak, limit, s.design.limit_warn_fraction), note, key)


def spring_line(s, name: str, length: np.ndarray) -> Line:
    r = s.rig
    home = r.spring_length_home_m
    lo, hi = float(length.min()), float(length.max())
    used = max((home - lo) / max(home - r.spring_linear_min_m, 1e-12),
               (hi - home) / max(r.spring_linear_max_m - home, 1e-12))
    return Line(f"{name} length", used, "of range",
                f"{r.spring_linear_min_m:g}-{r.spring_linear_max_m:g} m "
                "(rig.spring_linear_min_m, _max_m)", upper(used, 1.0, s.design.limit_warn_fraction),
                f"{lo:.3f}-{hi:.3f} m about {home:g} m", "rig.spring_linear_max_m")


def _tension(spring, elongation_m):
    """A spring's tension at ``elongation_m`` from its rest length (none in compression for a
    slack one)."""
    tension = spring.stiffness_n_per_m * elongation_m
    return np.maximum(tension, 0.0) if spring.slack else tension


def drive_lines(s, name: str, force: np.ndarray, speed: np.ndarray, axis: str,
                held: str | None = None) -> list[Line]:
    """Its peak force, I2t and peak speed; ``held``: what it holds (default its spring's
    tension with its pre-elongation)."""
    d, dr = s.design, s.drive
    # the wagon's kinetic friction against its motion (none while it holds: the spring's
    # tension is then the whole force)
    moving = np.abs(speed) > s.rig.stick_velocity_m_per_s
    force = force + np.where(moving, s.rig.drive_wagon_friction_n * np.sign(speed), 0.0)
    peak = float(np.max(np.abs(force)))
    rms = math.sqrt(float(np.mean(force ** 2)))
    tau = dr.thermal_time_constant_s
    theta = (rms / dr.continuous_force_n) ** 2 * (1 - math.exp(-s.duration_s / tau))
    _, vlim = dr.resolved()
    vpeak = float(np.max(np.abs(speed)))
    return [
        Line(f"{name} peak force{axis}", peak, "N", f"{dr.peak_force_n:g} N (drive.peak_force_n)",
             upper(peak, dr.peak_force_n, d.limit_warn_fraction),
             f"{held or 'spring tension with its pre-elongation'}, wagon inertia, its friction "
             "against its motion",
             "drive.peak_force_n"),
        Line(f"{name} I2t{axis}", theta, "", "1 (drive.continuous_force_n)",
             upper(theta, 1.0, d.limit_warn_fraction),
             f"RMS {rms:.3g} N against {dr.continuous_force_n:g} N continuous, after "
             f"{s.duration_s:g} s of tau {tau:g} s (at 1 the drive limits to continuous)",
             "drive.continuous_force_n"),
        Line(f"{name} peak speed{axis}", vpeak, "m/s", f"{vlim:g} m/s (drive.velocity_limit)",
             upper(vpeak, vlim, d.limit_warn_fraction), "", "drive.velocity_limit_m_per_s"),
    ]


def friction_line(s, response, k_static: float, axis: str) -> Line:
    d, r = s.design, s.rig
    force = float(np.max(np.abs(response.mooring_force_n)))
    ratio = r.friction_kinetic_n / force if force > 0 else (math.inf if r.friction_kinetic_n else 0.0)
    status = FAIL if ratio > d.friction_ratio_fail else WARN if ratio > d.friction_ratio_warn else PASS
    band = r.friction_static_n / k_static if k_static > 0 else math.inf
    return Line(f"friction / mooring force{axis}", ratio, "",
                f"{d.friction_ratio_warn:g} pass, {d.friction_ratio_fail:g} warn "
                "(design.friction_ratio_*)", status,
                f"kinetic {r.friction_kinetic_n:g} N against the mooring force's peak "
                f"{force:.3g} N; static {r.friction_static_n:g} N holds the floater within "
                f"+-{band * 1e3:.3g} mm ({for_scenario(s).length_to_full(band):.3g} m full scale)",
                "design.friction_ratio_warn")


def stability_model(s, fem: FemMooring) -> dict:
    """The stability model's K as `rthmt run scenarios/stability_map.toml` builds it
    (stability.fem_stiffness): K(i w) on stability.DEFAULT_FREQS_HZ (or ``design.band_points``
    as many) at ``map.stiffness_amplitude_full_m`` and, with the sine waves, K at the wave
    period over stability.WAVE_AMPLITUDES_FULL_M, so that the friction's damping comes from
    the carriage's own wave velocity at its own amplitude (stability.wave_velocity_m_per_s),
    solved with the mass as the map's model does. Through ``fem``'s cache, along its axis."""
    d = s.design
    freqs = (np.asarray(stability.DEFAULT_FREQS_HZ) if d.band_points == len(stability.DEFAULT_FREQS_HZ)
             else np.geomspace(0.5, 20.0, d.band_points))
    K = fem.dynamic(freqs, s.map.stiffness_amplitude_full_m)
    model = {"freqs_hz": [float(f) for f in freqs], "k_real_n_per_m": list(K.real),
             "k_imag_n_per_m": list(K.imag)}
    if s.rthmt.waves == "sine":
        amps = stability.WAVE_AMPLITUDES_FULL_M
        kw = [complex(fem.dynamic([1.0 / s.rthmt.wave_period_s], a)[0]) for a in amps]
        model["k_wave_table"] = {"amplitude_full_m": list(amps),
                                 "k_real_n_per_m": [k.real for k in kw],
                                 "k_imag_n_per_m": [k.imag for k in kw]}
    return model


def coupled_index(s, axis: str) -> int:
    """The place of FEM axis ``axis`` ("x", "y", "z") among the package's coupled DOFs."""
    from ..rig.package import package_of

    return [c.axis for c in package_of(s.rig).coupled].index("xyz".index(axis))


def axis_scenario(s, fl: Floater, axis: str):
    """``s`` as the stability model sees one coupled DOF: the mass that moves along it (the
    floater and its yoke) and, on the 2-DOF rig, the sine's share on that axis."""
    rthmt = s.rthmt
    if s.kind == "rthmt_2dof" and rthmt.waves == "sine":
        h = math.radians(rthmt.wave_heading_deg)
        share = abs(math.cos(h) if axis == "x" else math.sin(h))
        rthmt = dataclasses.replace(rthmt, wave_amplitude_counts=rthmt.wave_amplitude_counts * share)
    return dataclasses.replace(s, rthmt=rthmt,
                               rig=dataclasses.replace(s.rig, carriage_mass_kg=fl.moving_mass_kg))


def stability_lines(s, fl: Floater, fem: FemMooring, velocity: float | None, axis: str,
                    axis_name: str = "x") -> list[Line]:
    """The critical mass and the delay margin of rthmt_mj.design.stability, with the model
    the stability map uses (stability_model). ``velocity``: the predicted floater's velocity
    amplitude, the friction's damping where the model has no wave velocity of its own (no
    sine: the map's model would take 0.05 m/s [assumption])."""
    d = s.design
    model = stability_model(s, fem)
    sa = axis_scenario(s, fl, axis_name)
    freqs = np.asarray(model["freqs_hz"])
    latency = s.link.latency_s + sensor_delay_s(s)
    H = stability.link_response(s, freqs, latency)
    w = 2 * math.pi * freqs
    dof = coupled_index(s, axis_name)
    own = stability.wave_velocity_m_per_s(sa, model, dof=dof) is not None  # the map's V0

    def mass(extra_s: float) -> float:
        return stability.critical_mass(sa, model, link=H * np.exp(-1j * w * extra_s),
                                       friction_velocity_m_per_s=None if own else (velocity or None),
                                       dof=dof)

    m_crit = mass(0.0)
    margin = fl.mass_kg / m_crit if m_crit > 0 else math.inf
    status = FAIL if margin < 1 else WARN if margin < d.mass_margin_warn else PASS
    added = (f" ({s.rig.carriage_mass_kg:g} + {fl.added_mass_kg:.3g} added)" if fl.added_mass_kg
             else f" ({s.rig.carriage_mass_kg:g} + {fl.yoke_mass_kg:.3g} yoke)" if fl.yoke_mass_kg
             else "")
    lines = [Line(f"floater mass / critical mass{axis}", margin, "",
                  f">= {d.mass_margin_warn:g} pass, >= 1 warn (design.mass_margin_warn)", status,
                  f"critical {m_crit:.3g} kg, floater {fl.mass_kg:.4g} kg{added}: lighter "
                  "runs away (thesis 8.1.2)", "design.mass_margin_warn")]
    lines.append(delay_line(s, mass, m_crit, fl.mass_kg, axis))
    return lines


def first_delay_s(mass, floater_kg: float) -> float:
    """The least extra delay at which ``mass(extra_s)`` reaches ``floater_kg``: scanned
    upwards in steps of DELAY_SCAN_S, then bisected to 0.1 ms (the critical mass is not
    monotonic in the delay: past a few wave cycles of the loop's frequency the delay's phase
    wraps, and a bisection over the whole 0-0.5 s found a later crossing, 404 ms on the 2-DOF
    rig where the first is 40 ms); MAX_EXTRA_DELAY_S if none within it."""
    lo = 0.0
    while lo < MAX_EXTRA_DELAY_S:
        hi = min(lo + DELAY_SCAN_S, MAX_EXTRA_DELAY_S)
        if mass(hi) >= floater_kg:
            while hi - lo > 1e-4:
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if mass(mid) < floater_kg else (lo, mid)
            return lo
        lo = hi
    return MAX_EXTRA_DELAY_S


def delay_line(s, mass, m_crit: float, floater_kg: float, axis: str) -> Line:
    """The extra loop delay before ``mass(extra_s)``, the model's critical mass, first reaches
    the floater's ``floater_kg`` (first_delay_s)."""
    d = s.design
    delay = stability.effective_delay_s(s)
    extra = 0.0 if m_crit >= floater_kg else first_delay_s(mass, floater_kg)
    status = FAIL if extra <= 0 else WARN if extra < d.delay_margin_warn_s else PASS
    sensor = sensor_delay_s(s)
    parts = f"link {s.link.latency_s * 1e3:g} ms latency" + (
        f", optical sensor {sensor * 1e3:.3g} ms" if sensor else "")
    bound = " (at least: the search's bound)" if extra >= MAX_EXTRA_DELAY_S else ""
    return Line(f"delay margin{axis}", extra * 1e3, "ms",
                f">= {d.delay_margin_warn_s * 1e3:g} ms (design.delay_margin_warn_s)",
                status, f"extra delay{bound} before the model runs away, on a loop delay of "
                f"{delay * 1e3:.3g} ms ({parts})", "design.delay_margin_warn_s")


def coupled_lines(s, axes: list, mooring_factory=FemMooring) -> list[Line]:
    """The 2-DOF rig's critical mass and delay margin of the coupled loop
    (rthmt_mj.design.stability_2dof): both axes' loops and the mooring's 2 x 2 K(i w) where
    the FEM starts, the cross terms included. ``axes``: (axis, Floater) per coupled DOF."""
    d = s.design
    fems = [mooring_factory(s, a) for a, _ in axes]
    models = [stability_model(s, fem) for fem in fems]
    freqs = np.asarray(models[0]["freqs_hz"])
    amp = s.map.stiffness_amplitude_full_m
    K = np.empty((len(freqs), 2, 2), complex)
    for j, fem in enumerate(fems):
        for i, (a, _) in enumerate(axes):
            K[:, i, j] = (fem.cross_dynamic(freqs, amp, a) if hasattr(fem, "cross_dynamic")
                          else (fem.dynamic(freqs, amp) if i == j else 0.0))
    sas = [axis_scenario(s, fl, a) for a, fl in axes]
    yokes = [fl.yoke_mass_kg for _, fl in axes]
    latency = s.link.latency_s + sensor_delay_s(s)
    H = stability.link_response(s, freqs, latency)
    w = 2 * math.pi * freqs

    def solve(extra_s: float) -> dict:
        return stability_coupled.critical_mass(sas, models, freqs, K, H * np.exp(-1j * w * extra_s),
                                               yokes)

    r = solve(0.0)
    m_crit = r["critical_mass_kg"]
    carriage = s.rig.carriage_mass_kg
    margin = carriage / m_crit if m_crit > 0 else math.inf
    status = FAIL if margin < 1 else WARN if margin < d.mass_margin_warn else PASS
    apart = stability_coupled.critical_mass(sas, models, freqs, K, H, yokes, cross=False)
    k_ratio = float(np.max(np.abs(K[:, 0, 1] * K[:, 1, 0]) / np.abs(K[:, 0, 0] * K[:, 1, 1])))
    lines = [Line("carriage mass / critical mass (coupled)", margin, "",
                  f">= {d.mass_margin_warn:g} pass, >= 1 warn (design.mass_margin_warn)", status,
                  f"critical carriage {m_crit:.3g} kg (without the cross terms "
                  f"{apart['critical_mass_kg']:.3g} kg; |K_xy K_yx / K_xx K_yy| up to "
                  f"{k_ratio:.2g}), root at {r['frequency_hz']:.3g} Hz, carriage "
                  f"{carriage:.4g} kg (+ {yokes[0]:.3g} / {yokes[1]:.3g} kg yokes): lighter "
                  "runs away", "design.mass_margin_warn")]
    # the delay margin of the coupled loop, on the carriage's mass
    lines.append(delay_line(s, lambda e: solve(e)["critical_mass_kg"], m_crit, carriage,
                            " (coupled)"))
    return lines


def loop_lines(s, mooring_factory=FemMooring) -> list[Line]:
    """The lines of an RTHMT scenario; ``mooring_factory(s, axis)`` gives K (tests pass a
    design.mooring.LinearMooring)."""
    axes = ("x", "y") if s.kind == "rthmt_2dof" else ("x",)
    lines = []
    for axis in axes:
        tag = {"x": " (surge)", "y": " (sway)"}[axis] if len(axes) > 1 else ""
        fl_axis = floater(s, axis)
        fem = mooring_factory(s, axis)
        if s.kind == "pullout":  # held: the stiffness over the offsets it pulls to, no loop
            amp = for_scenario(s).length_to_full(s.pullout.max_offset_m)
            lines += [ln for ln in [stiffness_line(s, fem.static(amp), None, tag)] if ln]
            continue
        fo = forcing(s, fl_axis, axis)
        rsp = respond(s, fl_axis, fo, fem, s.design.forcing_points, axis=axis)
        k_static = fem.static(rsp.amplitude_full_m)
        forced = fo.kind != "none" or fo.floater_m is not None
        k_wave = complex(rsp.k_n_per_m[0]) if fo.kind == "sine" else None
        lines += [ln for ln in [stiffness_line(s, k_static, k_wave, tag)] if ln]
        if forced:
            lines += motion_lines(s, rsp, tag, axis)
            lines.append(friction_line(s, rsp, k_static, tag))
        # the carriage's velocity amplitude under the waves: friction's equivalent damping
        v = rsp.derivative(rsp.floater_m, 1)[rsp.t_s >= max(s.rthmt.waves_s, s.rthmt.run_s)]
        velocity = (math.sqrt(2) * float(np.std(v)) if forced and fl_axis.friction_kinetic_n
                    and len(v) else None)
        lines += stability_lines(s, fl_axis, fem, velocity, tag, axis)
    if s.kind == "rthmt_2dof":
        lines += coupled_lines(s, [(a, floater(s, a)) for a in axes], mooring_factory)
    return lines


def motion_lines(s, rsp, tag: str, axis: str = "x") -> list[Line]:
    """The floater's stroke (against this axis' own stroke limit, rthmt_mj/rig/limits.py)
    and, per drive of the package on this axis (by name and role), its stroke, its spring's
    length and its peak force, I2t and speed."""

    r = s.rig
    pkg = package_of(r)
    springs = springs_of(pkg, r)
    md = r.drive_wagon_mass_kg
    xc = rsp.floater_m
    limit, key = stroke_limit_of_axis(s, pkg, "xyz".index(axis))
    lines = [
        stroke_line(s, f"floater stroke{tag}", float(np.max(np.abs(xc))), limit, key,
                    f"K taken at {rsp.amplitude_full_m:.3g} m full scale")]
    drive_rows = []
    on_axis = [d for d, xd in zip(pkg.drives, rsp.drives_m) if xd is not None]
    # what the axis' springs (every drive's but a forcer's load link) pull the floater with
    spring_pull = 0.0
    for d, sp, xd in zip(pkg.drives, springs, rsp.drives_m):
        if xd is not None and d.model == "position":
            spring_pull = spring_pull + d.side * _tension(sp, sp.preelongation_m + d.side * (xd - xc))
    for d, sp, xd in zip(pkg.drives, springs, rsp.drives_m):
        if xd is None:  # on another axis
            continue
        # by role where the axis has one drive of it, else by role and name
        alone = sum(o.role == d.role for o in on_axis) == 1
        name = f"{d.role} drive" if alone else f"{d.role} drive {d.name}"
        spring = f"{d.role} spring" if alone else f"spring {d.spring}"
        # the stroke of its set point (an environmental drive's: the sine it is given)
        stroke = rsp.env_set_m if d.role == "environmental" else xd
        limit, limit_key = drive_limit(s, d)
        lines.append(stroke_line(s, f"{name} stroke{tag}", float(np.max(np.abs(stroke))),
                                 min(limit, r.end_switch_m), limit_key))
        if d.model == "force":
            # a forcer in torque mode on a stiff load link (no spring, no linear range): the
            # link holds what the mooring asks of the floater beside the axis' springs,
            # side * T = F_mooring - their pull
            tension = d.side * (rsp.mooring_force_n - spring_pull)
        else:
            # its spring: stretched by side (x_d - x_c) from home; it pulls the drive towards
            # the floater, so the drive holds side * tension besides its wagon's inertia
            stretch = d.side * (xd - xc)
            lines.append(spring_line(s, f"{spring}{tag}", r.spring_length_home_m + stretch))
            tension = _tension(sp, sp.preelongation_m + stretch)
        force = md * rsp.derivative(xd, 2) + d.side * tension
        rows = drive_lines(s, name, force, rsp.derivative(xd, 1), tag,
                           "load link tension" if d.model == "force" else None)
        if d.role == "mooring" and d.model == "position":
            # the twin's mooring drive also answers every step of the held FEM force (a new
            # value each 3-5 ms, thesis 8.2.3), which no smooth model here has
            # (docs/explanation/design-check.md)
            rows[1] = dataclasses.replace(rows[1], note=rows[1].note + "; not in it: the "
                                          "drive's answer to the held force's 3-5 ms steps "
                                          "(docs/explanation/design-check.md)")
        drive_rows += rows
    return lines + drive_rows


def prescribed_lines(s) -> list[Line]:
    """The dry rig's own tests: the strokes and forces they prescribe."""
    r, dr = s.rig, s.drive
    stroke, stroke_key = stroke_limit(s, package_of(r), 0)
    lines = []
    if s.kind == "decay":
        x = abs(s.decay.release_offset_m) + 2 * s.decay.release_scatter_m
        lines.append(stroke_line(s, "floater stroke", x, stroke, stroke_key,
                                 "release offset + 2 sigma scatter"))
        lines.append(spring_line(s, "springs", r.spring_length_home_m + np.array([-x, x])))
    elif s.kind in ("drive_sine", "drive_step"):
        x = s.sine.amplitude_m if s.kind == "drive_sine" else abs(s.step.step_m)
        side = s.sine.drive if s.kind == "drive_sine" else s.step.drive
        limit = dr.software_limit_left_m if side == "left" else dr.software_limit_right_m
        lines.append(stroke_line(s, f"{side} drive stroke", x, min(limit, r.end_switch_m),
                                 f"drive.software_limit_{side}_m"))
        lines.append(spring_line(s, f"{side} spring", r.spring_length_home_m + np.array([-x, x])))
        if s.kind == "drive_sine":
            w = 2 * math.pi / s.sine.period_s
            t = np.arange(0, s.sine.period_s, 1e-3)
            x_t = x * np.sin(w * t)
            force = -r.drive_wagon_mass_kg * w * w * x_t + r.spring_stiffness_n_per_m * (
                r.spring_preelongation_m + x_t)
            lines += drive_lines(s, f"{side} drive", force, x * w * np.cos(w * t), "")
    elif s.kind in ("friction_static", "friction_kinetic"):
        x = s.friction.tow_distance_m if s.kind == "friction_kinetic" else 0.0
        lines.append(stroke_line(s, "floater stroke", x, stroke, stroke_key, "tow distance"))
    return lines


def design_check(s, mooring_factory=FemMooring) -> dict:
    """All lines of scenario ``s`` and its status (the worst line)."""
    lines = loop_lines(s, mooring_factory) if s.kind in LOOP_KINDS else prescribed_lines(s)
    return {"scenario": s.name, "kind": s.kind, "status": worst(lines),
            "lines": [asdict(ln) for ln in lines]}


def format_table(result: dict) -> str:
    rows = [("quantity", "value", "limit", "status", "note")]
    for ln in result["lines"]:
        v = ln["value"]
        value = "inf" if v == math.inf else f"{v:.3g}"
        rows.append((ln["quantity"], f"{value} {ln['unit']}".strip(), ln["limit"],
                     ln["status"].upper() if ln["status"] != PASS else ln["status"], ln["note"]))
    widths = [max(len(r[i]) for r in rows) for i in range(4)]
    out = [f"design check: {result['scenario']} ({result['kind']})"]
    for r in rows:
        out.append("  ".join(c.ljust(wd) for c, wd in zip(r[:4], widths)) + "  " + r[4])
    out.append(f"status: {result['status']}")
    return "\n".join(out) + "\n"
