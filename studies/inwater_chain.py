"""Issue 32, item 2: the motion chains a basin can send the FEM, given the same hull motion.

The hull's true motion (surge, its velocity, heave, pitch) is a recorded RTHMT decay in water
(a run folder of ``rthmt run``; the study's default: the encoder run of
studies.inwater_mechanism). Each chain sees it through its sensors and runs its ST, compiled,
every 1 ms PLC cycle:

- ``thesis filter``: the optical tracker (rig/optical.py, 25 Hz) through ReadTracking /
  FB_PoseFilter (rigs/dry/plc), the twin's stand-in for the thesis' TwinCAT filter [3.5];
- ``tracker raw``: the same frames, held, no filter;
- ``fusion``: the same frames and the IMU (rig/imu.py) through ReadMotion / FB_SurgeFusion
  (rigs/hull/plc);
- ``encoder``: the carriage encoder's 1 um bit on the true surge (the dry rig's sensor: no
  delay, the twin's best case).

For each, against the true surge after the release: the delay (least squares of out - true =
offset - tau v), the RMS above 1 Hz (the staircase and the noise the FEM would get), the RMS
error, and the damping the mechanism adds (studies.inwater_mechanism: the springs' force
estimated in SurgeForce from the delayed surge, 2 k_spring tau) as a ratio of the surge
mode's critical damping 2 sqrt(k M) (k the FEM's stiffness on the run, M the hull and its
added mass).

    python -m studies.inwater_chain RUN_DIR [--out FILE.json] [--seed 0]
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

HF_HZ = 1.0  # as studies.inwater_mechanism
RELEASE_AFTER_S = 5.1  # 0.5 s after the decay's release (rthmt_decay_in_water.toml)
# the scans here are not paced: a loaded machine must not trip the 10 ms cycle watchdog
WATCHDOG_S = 5.0


def motion(run_dir: Path) -> dict:
    from rthmt_mj.record.timeseries import read_timeseries

    tab = read_timeseries(run_dir)
    d = {k: tab.column(k).to_numpy() for k in ("t_s", "surge_true_m", "carriage_velocity_m_per_s",
                                               "heave_m", "pitch_rad")}
    t = d["t_s"]
    d["accel_x"] = np.gradient(d["carriage_velocity_m_per_s"], t)
    d["accel_z"] = np.gradient(np.gradient(d["heave_m"], t), t)
    d["pitch_rate"] = np.gradient(d["pitch_rad"], t)
    return d


def _ry(theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def tracker_filter_writes(tracking, cycle_s: float) -> dict:
    """ReadTracking's settings for ``tracking`` as the dry package's start-up writes them
    (rigs/dry/rig.toml, its step "optical tracking"): PLC symbol -> value."""
    import dataclasses

    from rthmt_mj.loop.plc_setup import start_up
    from rthmt_mj.rig.package import package_of
    from rthmt_mj.scenario import load_scenario
    from rthmt_mj.shipped import SCENARIOS_DIR

    s = load_scenario(SCENARIOS_DIR / "rthmt_in_water.toml")
    s = dataclasses.replace(s, tracking=tracking, cycle_s=cycle_s)
    step = next(x for x in start_up(package_of(s.rig), s).steps if x.name == "optical tracking")
    return {k: v for k, v in step.writes.items() if k.startswith("ReadTracking.")}


def run_chains(m: dict, seed: int = 0, tracking=None, imu_cfg=None, fusion=None,
               cycle_s: float = 0.001, chains=("thesis filter", "tracker raw", "fusion",
                                              "encoder")) -> dict:
    """Each chain's output (m, per cycle) on the motion ``m``."""
    from rthmt_mj.plc.runtime import PLC
    from rthmt_mj.rig.fusion import FusionConfig, fusion_settings
    from rthmt_mj.rig.imu import Imu, ImuConfig, process_image as imu_image
    from rthmt_mj.rig.optical import OpticalTracker, TrackingConfig, process_image
    from rthmt_mj.shipped import PACKAGE_DIR

    tracking = tracking or TrackingConfig()
    imu_cfg = imu_cfg or ImuConfig()
    fusion = fusion or FusionConfig()
    dry, hull = PACKAGE_DIR / "rigs" / "dry" / "plc", PACKAGE_DIR / "rigs" / "hull" / "plc"
    n = len(m["t_s"])
    out = {c: np.empty(n) for c in chains}
    tracker = OpticalTracker(tracking, cycle_s, np.random.default_rng([seed, 21]))
    imu = Imu(imu_cfg, cycle_s, np.random.default_rng([seed, 22]))
    plcs = {}
    if "thesis filter" in chains or "tracker raw" in chains:
        for name, on in (("thesis filter", True), ("tracker raw", False)):
            if name in chains:
                p = PLC.from_files([dry / "GVL.st", dry / "FB_PoseFilter.st",
                                    dry / "ReadTracking.st"], ["ReadTracking"], cycle_s=cycle_s,
                                  watchdog_s=WATCHDOG_S)
                for sym, value in tracker_filter_writes(tracking, cycle_s).items():
                    p.write(sym, value)
                p.write("ReadTracking.bFilter", on)
                plcs[name] = (p, "ReadTracking", "GVL.SurgePosQTM")
    if "fusion" in chains:
        p = PLC.from_files([dry / "GVL.st", hull], ["ReadMotion"], cycle_s=cycle_s, watchdog_s=WATCHDOG_S)
        for sym, value in fusion_settings(fusion, tracking, imu_cfg, cycle_s).items():
            p.write(sym, value)
        plcs["fusion"] = (p, "ReadMotion", "ReadMotion.fSurge_m")
    qtm_names = {"qtm_frame": "nFrame", "qtm_x_mm": "fX_mm", "qtm_pitch_deg": "fPitch_deg",
                 "qtm_residual_mm": "fResidual_mm"}
    imu_names = {"imu_sample": "nImuSample", "imu_accel_x_m_per_s2": "fAccX",
                 "imu_gyro_y_rad_per_s": "fGyroY"}
    sent = None
    image = process_image(None)
    for k in range(n):
        t = k * cycle_s
        x, z, th = m["surge_true_m"][k], m["heave_m"][k], m["pitch_rad"][k]
        rot = _ry(th)
        if tracker.due(t):
            tracker.capture(t, (x, 0.0, z), rot)
        frame = tracker.cycle(t)
        if frame is not sent:
            sent = frame
            image = process_image(frame)
        if imu.due(t):
            imu.sample(t, (m["accel_x"][k], 0.0, m["accel_z"][k]), rot, m["pitch_rate"][k])
        im = imu_image(imu.cycle(t))
        for name, (p, prog, output) in plcs.items():
            for key, var in qtm_names.items():
                p.write(f"{prog}.{var}", image[key])
            if prog == "ReadMotion":
                for key, var in imu_names.items():
                    p.write(f"{prog}.{var}", im[key])
            p.scan()
            out[name][k] = p.read(output)
        if "encoder" in chains:
            out["encoder"][k] = round(x / 1e-6) * 1e-6
    return out


def chain_metrics(t, true_m, v_m_per_s, y_m, cycle_s: float = 0.001) -> dict:
    from scipy.signal import butter, sosfiltfilt

    keep = t >= RELEASE_AFTER_S
    e = y_m[keep] - true_m[keep]
    a = np.column_stack([np.ones(keep.sum()), -v_m_per_s[keep]])
    coef, *_ = np.linalg.lstsq(a, e, rcond=None)
    sos = butter(4, HF_HZ, btype="high", fs=1.0 / cycle_s, output="sos")
    return {"delay_s": float(coef[1]),
            "hf_rms_mm": 1e3 * float(np.sqrt(np.mean(sosfiltfilt(sos, y_m[keep]) ** 2))),
            "error_rms_mm": 1e3 * float(np.std(e))}


def main(argv=None) -> None:
    from rthmt_mj.rig.params import RigConfig

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", default=None)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--stiffness", type=float, default=None,
                    help="the surge mode's k (N/m, model); default: the run's FEM force fit")
    ap.add_argument("--mass", type=float, default=None,
                    help="hull + added mass (kg); default: studies.inwater_reference_check")
    args = ap.parse_args(argv)
    run = Path(args.run_dir)
    m = motion(run)
    out = run_chains(m, args.seed)
    if args.stiffness is None or args.mass is None:
        from studies import inwater_reference_check as rc

        from rthmt_mj.record.timeseries import read_timeseries
        from rthmt_mj.scaling import for_scenario
        from studies.inwater_mechanism import stiffness_damping

        s = rc.scenario()
        tab = read_timeseries(run)
        keep = m["t_s"] >= RELEASE_AFTER_S
        f = for_scenario(s).force_to_model(1.0) * tab.column("fem_force_full_n").to_numpy()
        k = args.stiffness or stiffness_damping(f[keep], m["surge_true_m"][keep],
                                                m["carriage_velocity_m_per_s"][keep])[0]
        hull = rc.hull_by_hand(s)
        mass = args.mass or hull["mass_kg"] + hull["added_mass_kg"]
    else:
        k, mass = args.stiffness, args.mass
    springs = 2 * RigConfig().spring_stiffness_n_per_m
    critical = 2 * math.sqrt(k * mass)
    rows = {}
    for name, y in out.items():
        r = chain_metrics(m["t_s"], m["surge_true_m"], m["carriage_velocity_m_per_s"], y)
        r["added_damping_ratio"] = springs * r["delay_s"] / critical
        rows[name] = r
    result = {"run": str(run), "stiffness_n_per_m": k, "mass_kg": mass,
              "critical_damping_n_s_per_m": critical, "chains": rows}
    text = json.dumps(result, indent=1)
    if args.out:
        Path(args.out).write_text(text)
    print(text)


if __name__ == "__main__":
    main()
