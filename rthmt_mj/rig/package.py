"""A rig package: a folder with ``rig.toml`` that says what the rig is, so that the loop can
run any rig without code of its own (issue 16). docs/your-own-rig.md explains it for a lab;
this module reads and checks the file (every problem one line naming the file and key).

    name, description
    model        the MJCF file (a path relative to the package folder)
    floater      the MJCF body the FEM's coupled points follow (the carriage, the hull)
    [plc]        sources (ST folder, TwinCAT project folder or .plcproj), tasks, io_map,
                 fp_exceptions (TwinCAT's task option, default true)
    [scales]     the PLC symbols the length and force scales are written into
    [link]       the PLC symbols of the link: fem_time, fault, trip, trip_cause, and
                 optionally wave_series, env_drive_zero, pullout, pullout_step,
                 pullout_encoder, pullout_surge, clock and run_ended (OPTIONAL_LINK;
                 the PLC's clock and end flag: `rthmt bridge` and `rthmt twin` need them)
    [[drives]]   one per drive: model (DRIVE_MODELS, default "position"), MJCF joint,
                 actuator, spring tendon, axis, side, role, and
                 the twin's signal names of its control word, set point, status word,
                 position, velocity and force ring (the I/O map links them to the PLC),
                 and its spring's own spring_stiffness_n_per_m, spring_preelongation_m,
                 spring_slack (SPRING_KEYS)
    [[coupled]]  one per coupled degree of freedom: MJCF joint, FEM axis, friction actuator,
                 encoder signal (encoder_type, encoder_bit_m, encoder_sign), yoke,
                 start_scatter, stroke_limit_m (the floater's stroke limit on this axis;
                 default rig.surge_limit_m), and its link symbols to_fem, from_fem,
                 position, command
    [trip_causes]  TripCause code = text
    [[start_up]]   appendix E as data: at (s or a scenario key) or after (an earlier
                 step's name, or let_go: the decay's hand letting go) with delay_s, name,
                 writes, wait_for, action, when
    [[constants]]  PLC symbols that follow scenario keys: symbol, key, per, factor
    in_water     the floater floats in the basin (hydrodynamics, waves; default false)
    fem_start    where the FEM's coupled points start: "deck" (its fairleads, the default)
                 or "equilibrium" (the lines' horizontal equilibrium, our FEM only)
    [defaults]   scenario keys of this rig ([defaults.rig] carriage_mass_kg = 10.0), under
                 the scenario's own values
    actuation    the mooring actuation: springs (the default), force, cable
    base         instead of all the above: another package (a folder against this one) with
                 the concept ``actuation`` put on (rthmt_mj/rig/concept_package.py), e.g.
                 rigs/force: base = "../dry", actuation = "force"; only name, description

A value in ``start_up.writes`` is a literal, or a table {key, per, factor, equals}: the scenario
key's value (``derived.*`` names what the loop computes: delay_compensation_s,
delay_compensation_measured, stamp_lead_s, delay_compensation_or_guard, drive_compensation,
wave_amplitude_x_counts, wave_amplitude_y_counts, waves_on; rthmt_mj/loop/plc_setup.py), divided by ``per``'s value, times
``factor``, or compared with ``equals``; with ``when`` (a scenario key) written only when that
key's value is true.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

from ..inputs import InputError, read_toml
from ..shipped import PACKAGE_DIR

# the shipped rig packages travel in the package (importlib.resources, rthmt_mj/shipped.py);
# no module outside rig/ knows where they are
RIGS_DIR = PACKAGE_DIR / "rigs"
CONCEPTS_DIR = RIGS_DIR / "concepts"

# the old rig.model values (a shipped package's MJCF file name) and the package each stands for
LEGACY_PACKAGES = ("dry", "hull")


def legacy_models() -> dict:
    """{the old rig.model value: the shipped package it stands for}."""
    return {load_package(shipped(n)).model.name: n for n in LEGACY_PACKAGES}
AXES = ("x", "y", "z")
# a coupled DOF's name by its axis: its channels (surge_m, sway_m) and scenario keys
# (rig.coupled.NAME)
DOF_NAMES = ("surge", "sway", "heave")
ACTIONS = ("start_fem", "release")
CONDITIONS = ("drives_following", "numerical_side_ready")
# what a start-up step may be timed after besides an earlier step (``after``): the decay's
# hand letting go of the floater (rthmt_mj/loop/hybrid.py; at the release step when nothing
# is pulled)
EVENTS = ("let_go",)
ROLES = ("mooring", "environmental")
# the drive models a rig class knows (rthmt_mj/rig/drive.py: position control over the
# control word and a set point in counts); a package names one per drive
DRIVE_MODELS = ("position", "force", "winch")  # force, winch: rthmt_mj/rig/actuation.py
DRIVE_SIGNALS = ("ctrl_word", "target", "status_word", "position", "velocity", "ring")
COUPLED_LINK = ("to_fem", "from_fem", "position", "command")
LINK_SYMBOLS = ("fem_time", "fault", "trip", "trip_cause")
# optional: the surge the PLC sends while the rig is held (pullout: its command, step per
# cycle, the encoder switch and the surge it sends, the thesis' ReadSurgePos.PULLOUT,
# pulloutStep, EMT, GVL.FromPlc)
# clock, run_ended: the PLC's clock (s) and its end-of-test flag, what `rthmt bridge` reads
# besides the coupled DOFs (a package served over ADS needs them: bridge/symbols.py)
OPTIONAL_LINK = ("wave_series", "env_drive_zero", "pullout", "pullout_step", "pullout_encoder",
                 "pullout_surge", "clock", "run_ended")
# what a [[drives]] entry may say of its spring (over the scenario's rig.spring_* keys, which
# are the defaults of every spring): its stiffness, pre-elongation at home, and whether it
# goes slack in compression (a tension spring or a cable: no push)
SPRING_KEYS = ("spring_stiffness_n_per_m", "spring_preelongation_m", "spring_slack")
# the floater's encoder per coupled DOF: the PLC type its counts wrap in, its bit and the
# sign of its count against the axis (the thesis' LM10: UDINT, 1 um, counting down [C.5])
ENCODER_TYPES = {"UDINT": (0, 2 ** 32), "DINT": (-2 ** 31, 2 ** 32), "UINT": (0, 2 ** 16),
                 "INT": (-2 ** 15, 2 ** 16), "ULINT": (0, 2 ** 64), "LINT": (-2 ** 63, 2 ** 64)}


@dataclass(frozen=True)
class DriveSpec:
    name: str
    joint: str
    actuator: str
    spring: str
    axis: int  # 0 x, 1 y, 2 z
    side: float  # -1 or +1: the side of the floater it pulls from
    role: str  # mooring | environmental
    signals: dict  # DRIVE_SIGNALS -> the twin's signal name ("" if it has none)
    model: str = "position"  # DRIVE_MODELS
    # its spring's own values (None: the scenario's rig.spring_stiffness_n_per_m /
    # rig.spring_preelongation_m); slack: no force in compression (rthmt_mj/rig/springs.py)
    spring_stiffness_n_per_m: float | None = None
    spring_preelongation_m: float | None = None
    spring_slack: bool = False
    # the scenario key of its set point's software limit (m, model scale): by default the
    # thesis' per role, drive.software_limit_left_m (mooring) / _right_m (environmental)
    software_limit: str = ""

    @property
    def limit_key(self) -> str:
        return self.software_limit or (
            "drive.software_limit_left_m" if self.role == "mooring" else
            "drive.software_limit_right_m")


@dataclass(frozen=True)
class CoupledSpec:
    joint: str
    axis: int
    stiction: str  # the MJCF actuator that holds the floater's dry friction on this axis
    encoder: str  # the twin signal of its encoder counts
    yoke: str  # an MJCF body that moves along with the floater on this axis ("": none)
    link: dict  # COUPLED_LINK -> PLC symbol
    # the encoder zeroes where friction left the floater at start-up, 1-2 cm from start to
    # start [5.2.13] (rig.start_position_scatter_m); false: at the springs' equilibrium
    start_scatter: bool = True
    encoder_type: str = "UDINT"  # ENCODER_TYPES
    encoder_bit_m: float = 1e-6
    encoder_sign: int = -1  # -1: moving towards +axis counts down
    # the floater's stroke limit along this axis (m; the PLC's trip on its position): None,
    # the scenario's rig.surge_limit_m (rthmt_mj/rig/limits.py)
    stroke_limit_m: float | None = None


@dataclass(frozen=True)
class StepSpec:
    at: object  # seconds, or a scenario key
    name: str
    writes: dict
    wait_for: str | None = None
    action: str | None = None
    when: str | None = None
    # timed relative to another step instead of ``at``: an earlier step's name or an EVENT,
    # ``delay_s`` (s, or a scenario key) after it
    after: str | None = None
    delay_s: object = 0.0


@dataclass(frozen=True)
class ConstantSpec:
    symbol: str
    key: str
    per: str | None = None
    factor: float = 1.0


@dataclass(frozen=True)
class RigPackage:
    folder: Path
    name: str
    description: str
    model: Path
    floater: str
    plc_sources: Path
    plc_tasks: list
    io_map: Path
    scales: dict  # length, force -> PLC symbol
    link: dict  # LINK_SYMBOLS (+ OPTIONAL_LINK) -> PLC symbol
    drives: list
    coupled: list
    trip_causes: dict
    start_up: list
    constants: list
    software_limits: dict = field(default_factory=dict)  # report name -> (min, max, per key)
    # scenario keys this rig has other than the defaults ([defaults.rig] carriage_mass_kg =
    # 10.0): a scenario's own values and --set win over them
    defaults: dict = field(default_factory=dict)
    # the mooring actuation (issue 18, rthmt_mj/rig/actuation.py CONCEPTS): which rig class
    # runs the package; plc_sources and io_map may then be lists (extra programs and I/O)
    actuation: str = "springs"
    extra_sources: tuple = ()
    extra_io_maps: tuple = ()
    fem_start: str = "deck"  # FEM_STARTS
    # the cable concept put onto the package (rthmt_mj/rig/concept_package.py): per coupled
    # axis (floater joint, mooring drive's joint, actuator, spring, (its two winches' names))
    # that rthmt_mj/rig/cable_model.py replaces by the winch pair in the package's MJCF; ()
    # the MJCF as it is
    cable_edit: tuple = ()
    # TwinCAT's task option "Floating Point Exceptions" ([plc] fp_exceptions): on, as
    # TwinCAT's default, a divide-by-zero or invalid operation stops the PLC with file:line;
    # off, IEEE NaN/inf (rthmt_mj/plc/stdlib.py runtime)
    fp_exceptions: bool = True
    # the floater floats in the basin (in_water = true): rthmt_mj.water's hydrodynamics act
    # on it (its MJCF has the column_* geoms the water reads), the waves are the basin's,
    # the numerical reference floats the same hull; false: a dry rig
    in_water: bool = False

    @property
    def source(self) -> str:
        return str(self.folder / "rig.toml")

    @property
    def dof(self) -> int:
        return len(self.coupled)


def _str(table, key, src, where, default=None):
    value = table.get(key, default)
    if value is None:
        raise InputError("missing", src, f"{where}{key}")
    if not isinstance(value, str) or (not value and default is None):
        raise InputError(f"expected a non-empty string, got {value!r}", src, f"{where}{key}")
    return value


def _table(table, key, src, required=True) -> dict:
    value = table.get(key, {} if not required else None)
    if value is None:
        raise InputError("missing table", src, key)
    if not isinstance(value, dict):
        raise InputError(f"expected a table [{key}]", src, key)
    return value


def _tables(table, key, src) -> list:
    value = table.get(key)
    if not isinstance(value, list) or not value or not all(isinstance(v, dict) for v in value):
        raise InputError(f"expected one or more [[{key}]] tables", src, key)
    return value


def _path(folder: Path, table, key, src, where="", kind="file") -> Path:
    path = (folder / _str(table, key, src, where)).resolve()
    if kind == "file" and not path.is_file():
        raise InputError(f"{path} is not a file", src, f"{where}{key}")
    if kind == "any" and not path.exists():
        raise InputError(f"{path} does not exist", src, f"{where}{key}")
    return path


def _unknown(table, allowed, src, where=""):
    for key in table:
        if key not in allowed:
            raise InputError(f"unknown key (expected one of {', '.join(allowed)})", src,
                             f"{where}{key}")


def _axis(value, src, key) -> int:
    if value not in AXES:
        raise InputError(f"expected one of {', '.join(AXES)}, got {value!r}", src, key)
    return AXES.index(value)


def _drive(t: dict, i: int, src: str) -> DriveSpec:
    w = f"drives[{i}]."
    _unknown(t, ("name", "model", "joint", "actuator", "spring", "axis", "side", "role",
                 *DRIVE_SIGNALS, *SPRING_KEYS, "software_limit"), src, w)
    model = t.get("model", "position")
    if model not in DRIVE_MODELS:
        raise InputError(f"expected one of {', '.join(DRIVE_MODELS)}, got {model!r}", src,
                         w + "model")
    side = t.get("side")
    if side not in (-1, 1):
        raise InputError(f"expected -1 or 1, got {side!r}", src, w + "side")
    role = _str(t, "role", src, w)
    if role not in ROLES:
        raise InputError(f"expected one of {', '.join(ROLES)}, got {role!r}", src, w + "role")
    signals = {k: _str(t, k, src, w, default="") for k in DRIVE_SIGNALS}
    # a winch reports no position to the PLC (its line's load cell is its feedback)
    needed = ("ctrl_word", "target", "status_word") + (("position",) if model != "winch" else ())
    for k in needed:
        if not signals[k]:
            raise InputError("missing", src, w + k)
    spring = {}
    for k in SPRING_KEYS[:2]:
        if k in t:
            v = t[k]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or v < 0 or \
                    (k == "spring_stiffness_n_per_m" and v <= 0):
                raise InputError(f"expected a {'positive' if 'stiff' in k else 'non-negative'} "
                                 f"number, got {v!r}", src, w + k)
            spring[k] = float(v)
    slack = t.get("spring_slack", False)
    if not isinstance(slack, bool):
        raise InputError(f"expected true or false, got {slack!r}", src, w + "spring_slack")
    return DriveSpec(_str(t, "name", src, w), _str(t, "joint", src, w),
                     _str(t, "actuator", src, w), _str(t, "spring", src, w),
                     _axis(t.get("axis"), src, w + "axis"), float(side), role, signals, model,
                     spring.get("spring_stiffness_n_per_m"), spring.get("spring_preelongation_m"),
                     slack, _str(t, "software_limit", src, w, default=""))


def _check_drive_models(drives, actuation: str, src: str) -> None:
    """A package's own drives and its actuation agree: forcers (model "force") make a force
    rig (``actuation = "force"``, its rig class rthmt_mj/rig/concepts.py ForceRig) and a force
    rig has one; a lab's own winches are not run yet (the shipped cable concept goes onto the
    thesis' PLC: rig.actuation = "cable")."""
    if actuation == "cable" or any(d.model == "winch" for d in drives):
        where = "actuation" if actuation == "cable" else \
            f"drives[{next(i for i, d in enumerate(drives) if d.model == 'winch')}].model"
        raise InputError("a package's own cable winches are not supported yet: the cable "
                         "concept goes onto a package with the thesis' PLC "
                         "(rig.actuation = \"cable\", rigs/cable)", src, where)
    forcers = [i for i, d in enumerate(drives) if d.model == "force"]
    if actuation == "force" and not forcers:
        raise InputError("a force rig needs a drive of model \"force\" (a forcer on a load "
                         "link) in [[drives]]", src, "actuation")
    if forcers and actuation != "force":
        raise InputError("a drive of model \"force\" makes a force rig: say "
                         "actuation = \"force\" at the top of rig.toml", src,
                         f"drives[{forcers[0]}].model")


def _coupled(t: dict, i: int, src: str) -> CoupledSpec:
    w = f"coupled[{i}]."
    _unknown(t, ("joint", "axis", "stiction", "encoder", "yoke", "start_scatter",
                 "encoder_type", "encoder_bit_m", "encoder_sign", "stroke_limit_m",
                 *COUPLED_LINK), src, w)
    scatter = t.get("start_scatter", True)
    if not isinstance(scatter, bool):
        raise InputError(f"expected true or false, got {scatter!r}", src, w + "start_scatter")
    kind = t.get("encoder_type", "UDINT")
    if kind not in ENCODER_TYPES:
        raise InputError(f"expected one of {', '.join(ENCODER_TYPES)}, got {kind!r}", src,
                         w + "encoder_type")
    bit = t.get("encoder_bit_m", 1e-6)
    if isinstance(bit, bool) or not isinstance(bit, (int, float)) or not bit > 0:
        raise InputError(f"expected a positive number, got {bit!r}", src, w + "encoder_bit_m")
    sign = t.get("encoder_sign", -1)
    if sign not in (-1, 1) or isinstance(sign, bool):
        raise InputError(f"expected -1 or 1, got {sign!r}", src, w + "encoder_sign")
    stroke = t.get("stroke_limit_m")
    if stroke is not None and (isinstance(stroke, bool) or not isinstance(stroke, (int, float))
                               or not (stroke > 0 and math.isfinite(stroke))):
        raise InputError(f"expected metres > 0, got {stroke!r}", src, w + "stroke_limit_m")
    return CoupledSpec(_str(t, "joint", src, w), _axis(t.get("axis"), src, w + "axis"),
                       _str(t, "stiction", src, w), _str(t, "encoder", src, w),
                       _str(t, "yoke", src, w, default=""),
                       {k: _str(t, k, src, w) for k in COUPLED_LINK}, scatter, kind,
                       float(bit), int(sign), None if stroke is None else float(stroke))


def _value_spec(value, src, key):
    if isinstance(value, (bool, int, float)):
        return value
    if isinstance(value, dict):
        _unknown(value, ("key", "per", "factor", "equals", "when"), src, key + ".")
        _str(value, "key", src, key + ".")
        if "factor" in value and isinstance(value["factor"], bool) or \
                not isinstance(value.get("factor", 1.0), (int, float)):
            raise InputError("expected a number", src, key + ".factor")
        return dict(value)
    raise InputError(f"expected a number, a boolean or a {{key = ...}} table, got {value!r}",
                     src, key)


def _step(t: dict, i: int, src: str) -> StepSpec:
    w = f"start_up[{i}]."
    _unknown(t, ("at", "after", "delay_s", "name", "writes", "wait_for", "action", "when"),
             src, w)
    at, after, delay = t.get("at"), t.get("after"), t.get("delay_s", 0.0)
    if (at is None) == (after is None):
        raise InputError("give either at (seconds or a scenario key) or after (an earlier "
                         "step's name or " + ", ".join(EVENTS) + ")", src, w + "at")
    if after is None and (isinstance(at, bool) or not isinstance(at, (int, float, str))):
        raise InputError(f"expected seconds or a scenario key, got {at!r}", src, w + "at")
    if after is not None and not isinstance(after, str):
        raise InputError(f"expected a step's name, got {after!r}", src, w + "after")
    if "delay_s" in t and after is None:
        raise InputError("delay_s times a step after another (after = ...)", src, w + "delay_s")
    if isinstance(delay, bool) or not isinstance(delay, (int, float, str)) or \
            isinstance(delay, (int, float)) and not (0 <= delay < 1e9):
        raise InputError(f"expected seconds >= 0 or a scenario key, got {delay!r}", src,
                         w + "delay_s")
    writes = t.get("writes", {})
    if not isinstance(writes, dict):
        raise InputError("expected a table of PLC symbol = value", src, w + "writes")
    writes = {sym: _value_spec(v, src, f"{w}writes.{sym}") for sym, v in writes.items()}
    wait_for = t.get("wait_for")
    if wait_for is not None and wait_for not in CONDITIONS:
        raise InputError(f"expected one of {', '.join(CONDITIONS)}, got {wait_for!r}", src,
                         w + "wait_for")
    action = t.get("action")
    if action is not None and action not in ACTIONS:
        raise InputError(f"expected one of {', '.join(ACTIONS)}, got {action!r}", src,
                         w + "action")
    when = t.get("when")
    if when is not None and not isinstance(when, str):
        raise InputError("expected a scenario key", src, w + "when")
    return StepSpec(at, _str(t, "name", src, w), writes, wait_for, action, when, after,
                    delay if isinstance(delay, str) else float(delay))


def _constant(t: dict, i: int, src: str) -> ConstantSpec:
    w = f"constants[{i}]."
    _unknown(t, ("symbol", "key", "per", "factor"), src, w)
    factor = t.get("factor", 1.0)
    if isinstance(factor, bool) or not isinstance(factor, (int, float)):
        raise InputError(f"expected a number, got {factor!r}", src, w + "factor")
    per = t.get("per")
    if per is not None and not isinstance(per, str):
        raise InputError("expected a scenario key", src, w + "per")
    return ConstantSpec(_str(t, "symbol", src, w), _str(t, "key", src, w), per, float(factor))


TOP_KEYS = ("name", "description", "model", "floater", "plc", "scales", "link", "drives",
            "coupled", "trip_causes", "start_up", "constants", "software_limits", "defaults",
            "actuation", "fem_start", "base", "in_water")
# a package made of another and a concept (rigs/force: base = "../dry", actuation = "force")
BASE_KEYS = ("name", "description", "base", "actuation")
ACTUATIONS = ("springs", "force", "cable")
# where the FEM's coupled points start (rthmt_mj/loop/hybrid.py): the deck's fairleads, or
# the lines' horizontal equilibrium (a mooring that does not balance at its fairleads)
FEM_STARTS = ("deck", "equilibrium")


def _paths(folder, plc, key, src, kind):
    """[plc] sources / io_map: one path, or a list of them (the first, the rest)."""
    value = plc.get(key)
    if isinstance(value, list) and value:
        paths = [_path(folder, {key: v}, key, src, "plc.", kind=kind) for v in value]
        return paths[0], tuple(paths[1:])
    return _path(folder, plc, key, src, "plc.", kind=kind), ()


# the packages read in this process, by folder and their files' (path, mtime, size): a run
# resolves its package once, however many rooms ask (a RigPackage is frozen, so one may be
# shared); an edited rig.toml (or its base's) is read again
_LOADED: dict = {}


def _chain(folder: Path) -> list:
    """The rig.toml files a package is read from: its own and its bases'."""
    files, seen = [], set()
    while folder not in seen and (folder / "rig.toml").is_file():
        seen.add(folder)
        files.append(folder / "rig.toml")
        base = read_toml(folder / "rig.toml", what="rig package file").get("base")
        if not isinstance(base, str):
            break
        folder = (folder / base).resolve()
    return files


def _stats(files) -> tuple:
    try:
        return tuple((f.stat().st_mtime_ns, f.stat().st_size) for f in files)
    except OSError:
        return ()


def load_package(folder: str | Path) -> RigPackage:
    """The rig package in ``folder`` (its rig.toml), checked as data; what the MJCF and the
    PLC must hold is checked by ``rthmt rig check`` (rthmt_mj.rig.check)."""
    folder = Path(folder).resolve()
    if not folder.is_dir():
        raise InputError("rig package not found (a folder with rig.toml)", str(folder))
    hit = _LOADED.get(folder)
    if hit is not None and hit[1] and _stats(hit[0]) == hit[1]:
        return hit[2]
    pkg = _load(folder)
    files = _chain(folder)
    _LOADED[folder] = (files, _stats(files), pkg)
    return pkg


def _load(folder: Path) -> RigPackage:
    path = folder / "rig.toml"
    t = read_toml(path, what="rig package file")
    src = str(path)
    _unknown(t, TOP_KEYS, src)
    if "base" in t:
        if set(t) <= set(BASE_KEYS) and "actuation" in t:
            return _based(folder, t, src)
        t = merged_table(folder, t, src)
    return _from_table(folder, t, src)


def _from_table(folder: Path, t: dict, src: str) -> RigPackage:
    """A package from its table (a rig.toml's, or a base's merged with its differences)."""
    plc = _table(t, "plc", src)
    _unknown(plc, ("sources", "tasks", "io_map", "fp_exceptions"), src, "plc.")
    fp_exceptions = plc.get("fp_exceptions", True)
    if not isinstance(fp_exceptions, bool):
        raise InputError(f"expected true or false, got {fp_exceptions!r}", src, "plc.fp_exceptions")
    tasks = plc.get("tasks", ["MAIN"])
    if not isinstance(tasks, list) or not tasks or not all(isinstance(x, str) for x in tasks):
        raise InputError("expected a list of program names", src, "plc.tasks")
    scales = _table(t, "scales", src)
    _unknown(scales, ("length", "force"), src, "scales.")
    link = _table(t, "link", src)
    _unknown(link, LINK_SYMBOLS + OPTIONAL_LINK, src, "link.")
    link_syms = {k: _str(link, k, src, "link.") for k in LINK_SYMBOLS}
    link_syms.update({k: _str(link, k, src, "link.") for k in OPTIONAL_LINK if k in link})
    drives = [_drive(d, i, src) for i, d in enumerate(_tables(t, "drives", src))]
    coupled = [_coupled(c, i, src) for i, c in enumerate(_tables(t, "coupled", src))]
    if len(coupled) > 6:
        raise InputError(f"at most 6 coupled degrees of freedom, got {len(coupled)}", src,
                         "coupled")
    axes = [c.axis for c in coupled]
    if len(set(axes)) != len(axes):
        raise InputError("two coupled degrees of freedom on one axis", src, "coupled")
    for i, d in enumerate(drives):
        if d.axis not in axes:
            raise InputError(f"axis {AXES[d.axis]} is not a coupled degree of freedom", src,
                             f"drives[{i}].axis")
    causes = {}
    for code, text in _table(t, "trip_causes", src).items():
        if not code.isdigit() or not isinstance(text, str):
            raise InputError("expected an integer code = text", src, f"trip_causes.{code}")
        causes[int(code)] = text
    start_up = [_step(s, i, src) for i, s in enumerate(_tables(t, "start_up", src))]
    for i, step in enumerate(start_up):
        earlier = [s.name for s in start_up[:i]]
        if step.after is not None and step.after not in earlier + list(EVENTS):
            raise InputError(f"{step.after!r} is no earlier step (earlier: "
                             f"{', '.join(earlier) or 'none'}) nor one of {', '.join(EVENTS)}",
                             src, f"start_up[{i}].after")
    constants = [_constant(c, i, src) for i, c in enumerate(t.get("constants", []))
                 if isinstance(c, dict)]
    limits = {}
    for name, spec in _table(t, "software_limits", src, required=False).items():
        if not (isinstance(spec, list) and len(spec) == 3 and all(isinstance(x, str) for x in spec)):
            raise InputError("expected [min symbol, max symbol, per-bit scenario key]", src,
                             f"software_limits.{name}")
        limits[name] = tuple(spec)
    actuation = t.get("actuation", "springs")
    if actuation not in ACTUATIONS:
        raise InputError(f"expected one of {', '.join(ACTUATIONS)}, got {actuation!r}", src,
                         "actuation")
    _check_drive_models(drives, actuation, src)
    fem_start = t.get("fem_start", "deck")
    if fem_start not in FEM_STARTS:
        raise InputError(f"expected one of {', '.join(FEM_STARTS)}, got {fem_start!r}", src,
                         "fem_start")
    in_water = t.get("in_water", False)
    if not isinstance(in_water, bool):
        raise InputError(f"expected true or false, got {in_water!r}", src, "in_water")
    sources, extra_sources = _paths(folder, plc, "sources", src, "any")
    io_map, extra_io = _paths(folder, plc, "io_map", src, "file")
    return RigPackage(
        folder, _str(t, "name", src, ""), _str(t, "description", src, "", default=""),
        _path(folder, t, "model", src), _str(t, "floater", src, ""),
        sources, list(tasks), io_map,
        {k: _str(scales, k, src, "scales.") for k in ("length", "force")}, link_syms,
        drives, coupled, causes, start_up, constants, limits,
        _table(t, "defaults", src, required=False), actuation, extra_sources, extra_io,
        fem_start, fp_exceptions=fp_exceptions, in_water=in_water)


PATH_KEYS = (("model",), ("plc", "sources"), ("plc", "io_map"))


def _absolute(t: dict, folder: Path) -> dict:
    """``t`` with its file paths (model, plc.sources, plc.io_map) made absolute against
    ``folder``, so that a table keeps its meaning when merged into another folder's."""
    import copy

    t = copy.deepcopy(t)
    for keys in PATH_KEYS:
        table = t
        for k in keys[:-1]:
            table = table.get(k) if isinstance(table.get(k), dict) else {}
        value = table.get(keys[-1])
        if isinstance(value, str):
            table[keys[-1]] = str((folder / value).resolve())
        elif isinstance(value, list):
            table[keys[-1]] = [str((folder / v).resolve()) if isinstance(v, str) else v
                               for v in value]
    return t


def _merge(base, mine):
    """``mine`` over ``base``: a table key by key, an array of tables entry by entry (the
    n-th entry's keys over the base's n-th), any other value replaced."""
    if isinstance(base, dict) and isinstance(mine, dict):
        out = dict(base)
        for k, v in mine.items():
            out[k] = _merge(base[k], v) if k in base else v
        return out
    if isinstance(base, list) and isinstance(mine, list) and \
            all(isinstance(x, dict) for x in base + mine):
        return [_merge(base[i], m) if i < len(base) else m for i, m in enumerate(mine)] + \
            base[len(mine):]
    return mine


def merged_table(folder: Path, t: dict, src: str, seen: tuple = ()) -> dict:
    """A package written as its differences from another (``base``, a folder against this
    one: rigs/hull is rigs/dry on a hull): the base's table, its paths absolute, with this
    file's keys merged over it (``_merge``) and this file's paths read against its folder."""
    if "actuation" in t and t["actuation"] != "springs":
        raise InputError("a package with differences from its base keeps the base's "
                         "actuation; put a concept on with base and actuation alone", src,
                         "actuation")
    base = _path(folder, t, "base", src, kind="any")
    if base == folder or base in seen:
        raise InputError("a package cannot be its own base", src, "base")
    bsrc = str(base / "rig.toml")
    if not (base / "rig.toml").is_file():
        raise InputError(f"no rig package (a folder with rig.toml) at {base}", src, "base")
    bt = read_toml(base / "rig.toml", what="rig package file")
    _unknown(bt, TOP_KEYS, bsrc)
    if "base" in bt:
        if set(bt) <= set(BASE_KEYS) and "actuation" in bt:
            raise InputError("the base puts a concept on its own base: name that one",
                             src, "base")
        bt = merged_table(base, bt, bsrc, seen + (folder,))
    mine = {k: v for k, v in t.items() if k != "base"}
    return _merge(_absolute(bt, base), _absolute(mine, folder))


def _based(folder: Path, t: dict, src: str) -> RigPackage:
    """A package that is another (``base``, a folder against this one) with an actuation
    concept put on (rthmt_mj/rig/concept_package.py), under its own name."""
    from .concept_package import with_actuation

    _unknown(t, BASE_KEYS, src)
    base = _path(folder, t, "base", src, kind="any")
    if base == folder:
        raise InputError("a package cannot be its own base", src, "base")
    pkg = load_package(base)
    pkg = with_actuation(pkg, _str(t, "actuation", src, ""), key="actuation")
    return replace(pkg, folder=folder, name=_str(t, "name", src, ""),
                   description=_str(t, "description", src, "", default=pkg.description))


def in_water(rig_config) -> bool:
    """The scenario's rig floats in the basin (its package's ``in_water``)."""
    return package_of(rig_config).in_water


def package_summary(pkg: RigPackage) -> dict:
    """What a run's summary says of its rig (the report's labels read it): its name, floater,
    whether it floats, and its drives by name with their role, axis and side."""
    return {"name": pkg.name, "floater": pkg.floater, "in_water": pkg.in_water,
            "drives": [{"name": d.name, "role": d.role, "axis": AXES[d.axis], "side": int(d.side)}
                       for d in pkg.drives]}


def shipped(name: str) -> Path:
    return RIGS_DIR / name


def shipped_names() -> list[str]:
    return sorted(p.name for p in RIGS_DIR.iterdir() if (p / "rig.toml").is_file())


def find_package(value: str, folder: Path, source: str, key: str = "rig.package") -> Path:
    """``rig.package`` as a folder: a path against ``folder`` (the scenario file's), or a
    shipped package by name ("dry" or "rigs/dry")."""
    path = Path(value)
    candidate = path if path.is_absolute() else folder / path
    if (candidate / "rig.toml").is_file():
        return candidate.resolve()
    name = path.name
    if not path.is_absolute() and len(path.parts) <= 2 and (path.parent in (Path("."), Path("rigs"))) \
            and (shipped(name) / "rig.toml").is_file():
        return shipped(name)
    raise InputError(f"no rig package (a folder with rig.toml) at {candidate}; shipped: "
                     f"{', '.join(shipped_names())}", source, key)


def package_of(rig_config) -> RigPackage:
    """The package a RigConfig names (``rig.package``), or the shipped one of its old
    ``rig.model`` value (the dry rig by default)."""
    from .concept_package import with_actuation

    if rig_config.package:
        pkg = load_package(rig_config.package)
    else:
        pkg = load_package(shipped(legacy_models().get(rig_config.model, "dry")))
    return with_actuation(pkg, getattr(rig_config, "actuation", ""))
