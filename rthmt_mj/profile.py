"""Per-cycle cost of a hybrid loop, by part: numbers measured, not estimated (issue 22 item 3).

``instrument(run)`` wraps the parts of a built run (rthmt_mj.loop.hybrid.HybridRun, any
rig package) in ``time.perf_counter_ns`` accumulators, on the instance only: nothing in the
loop's code changes, and a run that is not instrumented pays nothing. Parts nest (the FEM's
step inside the link exchange, the physics inside the rig's cycle); each row of the table is
its part's own (exclusive) time, so the rows add up to the loop's wall:

    rig physics    MuJoCo's mj_step (RigModel.step less the water loads)
    water loads    the hull's loads before every physics step (Hydrodynamics.apply)
    rig drives     the drives' cascade, actuator parameters, stiction: rig.cycle less the rest
    sensors        encoders and force rings into the %I* image (rig._update_inputs)
    PLC scan       the generated programs' run() (the ST); on the compiled path the kernel's
                   scan (rthmt_mj/plc/flat.py)
    PLC image      plc.write_inputs and the rest of plc.scan: the %I* copy into the programs'
                   variables, the clock and watchdog, the %Q* image
    FEM            fem.step, per call (the loop's FEM sub-steps)
    FEM start      the static equilibrium where RTHMT starts (run._start_fem), once a run
    link           link.deliver, link.publish and the exchange's own work (translate, checks)
    tracking       the optical tracking model (the hull in water)
    recording      writer.append (the time series, with its Parquet flushes)
    observer       observer.cycle (Rerun), when there is one
    loop body      what is left: the loop's own Python (the start-up sequence, the row, symbols)

The wrappers cost about 0.1-0.2 us a call (measured: ``overhead_us_per_cycle``), which the
table reports beside the cycle.
"""
from __future__ import annotations

import time

PARTS = ("rig physics", "water loads", "rig drives", "sensors", "PLC scan", "PLC image",
         "FEM", "FEM start", "link", "tracking", "recording", "observer", "loop body")


class Profile:
    def __init__(self):
        self.ns = {p: 0 for p in PARTS}
        self.calls = {p: 0 for p in PARTS}
        self._stack: list[list] = []  # [part, child ns] of the open wrappers
        self.wrapped_calls = 0

    def wrap(self, part: str, fn):
        """``fn`` timed as ``part``; its callees that are wrapped too are subtracted."""
        stack, ns, calls, clock = self._stack, self.ns, self.calls, time.perf_counter_ns

        def timed(*args, **kwargs):
            frame = [0]
            stack.append(frame)
            t0 = clock()
            try:
                return fn(*args, **kwargs)
            finally:
                dt = clock() - t0
                stack.pop()
                ns[part] += dt - frame[0]
                calls[part] += 1
                if stack:
                    stack[-1][0] += dt
        return timed


class _TimedProgram:
    """A task program whose run() is timed (generated classes have __slots__)."""

    def __init__(self, prog, timed_run):
        self._prog, self.run = prog, timed_run


def instrument(run) -> Profile:
    """Wrap ``run``'s parts (see the module's docstring); returns the accumulators."""
    prof = Profile()
    rig, plc = run.rig, run.plc
    model = getattr(rig, "model", None)
    if model is not None and hasattr(model, "step"):
        model.step = prof.wrap("rig physics", model.step)
    if getattr(model, "hydro", None) is not None:
        model.hydro.apply = prof.wrap("water loads", model.hydro.apply)
    rig.cycle = prof.wrap("rig drives", rig.cycle)
    rig._update_inputs = prof.wrap("sensors", rig._update_inputs)
    plc.write_inputs = prof.wrap("PLC image", plc.write_inputs)
    if getattr(plc, "engine", "interpreted") == "compiled":  # the numba kernel's one call
        plc._scan = prof.wrap("PLC scan", plc._scan)
    else:
        plc.task = [_TimedProgram(p, prof.wrap("PLC scan", p.run)) for p in plc.task]
    plc.scan = prof.wrap("PLC image", plc.scan)  # less the programs' run()
    run.fem.step = prof.wrap("FEM", run.fem.step)
    coupling = run.coupling  # the FEM's side of the link (link/coupling.py)
    coupling.start = prof.wrap("FEM start", coupling.start)
    run.link.deliver = prof.wrap("link", run.link.deliver)
    run.link.publish = prof.wrap("link", run.link.publish)
    coupling.exchange = prof.wrap("link", coupling.exchange)
    if getattr(run, "tracking", None) is not None:
        run.tracking.cycle = prof.wrap("tracking", run.tracking.cycle)
    if run.writer is not None:
        run.writer.append = prof.wrap("recording", run.writer.append)
    if run.observer is not None:
        run.observer.cycle = prof.wrap("observer", run.observer.cycle)
    return prof


def wrapper_overhead_ns(prof_calls: int) -> float:
    """What ``prof_calls`` calls through an empty wrapper cost on this machine, measured."""
    p = Profile()
    f = p.wrap("loop body", lambda: None)
    n = 20000
    t0 = time.perf_counter_ns()
    for _ in range(n):
        f()
    wrapped = time.perf_counter_ns() - t0
    g = lambda: None  # noqa: E731 - the same call, unwrapped
    t0 = time.perf_counter_ns()
    for _ in range(n):
        g()
    bare = time.perf_counter_ns() - t0
    return max(wrapped - bare, 0) / n * prof_calls


def table(prof: Profile, wall_s: float, cycles: int, fem_steps: int) -> dict:
    """Per part: us per PLC cycle, share of the wall, calls; the loop body is the rest."""
    measured = sum(v for k, v in prof.ns.items() if k != "loop body")
    prof.ns["loop body"] = max(int(wall_s * 1e9) - measured, 0)
    prof.calls["loop body"] = cycles
    rows = {}
    for part in PARTS:
        ns = prof.ns[part]
        if not ns and not prof.calls[part]:
            continue
        row = {"us_per_cycle": round(ns / cycles / 1e3, 2),
               "share": round(ns / (wall_s * 1e9), 3), "calls": prof.calls[part]}
        if part == "FEM" and fem_steps:
            row["us_per_fem_step"] = round(ns / fem_steps / 1e3, 1)
        rows[part] = row
    calls = sum(prof.calls[p] for p in PARTS if p != "loop body")
    return {"cycles": cycles, "wall_s": round(wall_s, 3),
            "us_per_cycle": round(wall_s / cycles * 1e6, 2),
            "overhead_us_per_cycle": round(wrapper_overhead_ns(calls) / cycles / 1e3, 2),
            "parts": rows}


def format_table(t: dict) -> str:
    lines = [f"{'part':14s}{'us/cycle':>10s}{'share':>8s}{'calls':>10s}"]
    for part, row in t["parts"].items():
        extra = f"   ({row['us_per_fem_step']} us a FEM step)" if "us_per_fem_step" in row else ""
        lines.append(f"{part:14s}{row['us_per_cycle']:>10.2f}{row['share'] * 100:>7.1f}%"
                     f"{row['calls']:>10d}{extra}")
    lines.append(f"{'cycle':14s}{t['us_per_cycle']:>10.2f}{100.0:>7.1f}%{t['cycles']:>10d}")
    lines.append(f"(wrappers' own cost, included above: {t['overhead_us_per_cycle']} us a cycle)")
    return "\n".join(lines)
