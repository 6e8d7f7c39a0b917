"""An actuation concept put onto a rig package (issue 18): ``rig.actuation = "force"`` or
``"cable"`` on any 1-DOF package with the thesis' PLC and I/O map (rigs/dry, rigs/hull, a
lab's copy), so that every scenario runs with every concept without a second copy of the
package. What a concept adds is data beside its ST (rthmt_mj/plc/st_actuation/force.toml,
cable.toml): its programs and tasks, its I/O map, the mooring drive's new keys (force) or
the drives that replace it (cable: the winch pair, whose MJCF rthmt_mj/rig/cable_model.py
puts in place of the drive's), and its PLC constants.

rigs/force and rigs/cable are rigs/dry with the concept put on (rig.toml ``base``).
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

from ..inputs import InputError, read_toml
from .package import ROOT, RigPackage, _constant, _drive

CONCEPT_DIR = ROOT / "rthmt_mj" / "plc" / "st_actuation"
THESIS_IO = (ROOT / "rthmt_mj" / "plc" / "st" / "rig_io.toml").resolve()
CONCEPTS = ("force", "cable")


def concept_file(concept: str) -> Path:
    return CONCEPT_DIR / f"{concept}.toml"


def _mooring_drive(pkg: RigPackage, source: str, key: str) -> int:
    axis = pkg.coupled[0].axis
    found = [i for i, d in enumerate(pkg.drives) if d.role == "mooring" and d.axis == axis]
    if len(found) != 1 or pkg.drives[found[0]].model != "position":
        raise InputError(f"a concept replaces one position-controlled mooring drive; "
                         f"{pkg.name} has {len(found)} on its coupled axis", source, key)
    return found[0]


def with_actuation(pkg: RigPackage, concept: str, key: str = "rig.actuation",
                   source: str | None = None) -> RigPackage:
    """``pkg`` with ``concept`` (force, cable) as its mooring actuation; '' or its own
    concept: ``pkg`` as it is. A problem is one InputError naming ``source`` (default the
    package's rig.toml) and ``key``."""
    if concept in ("", pkg.actuation):
        return pkg
    src = source or pkg.source
    if concept == "springs":
        raise InputError(f"{pkg.name}'s mooring is {pkg.actuation!r}; the springs are its base "
                         "package's (name that package instead)", src, key)
    if concept not in CONCEPTS:
        raise InputError(f"expected one of springs, {', '.join(CONCEPTS)}, got {concept!r}",
                         src, key)
    if pkg.actuation != "springs":
        raise InputError(f"the package's mooring is already {pkg.actuation!r}: a concept goes "
                         "onto a package with the thesis' springs", src, key)
    if pkg.dof != 1:
        raise InputError(f"the {concept} concept is built for 1-DOF packages; {pkg.name} "
                         f"couples {pkg.dof}", src, key)
    if pkg.extra_io_maps or (pkg.io_map.resolve() != THESIS_IO and read_toml(pkg.io_map)
                             != read_toml(THESIS_IO)):
        raise InputError(f"the {concept} concept's I/O map replaces appendix C's "
                         f"({THESIS_IO}); {pkg.name} has another ({pkg.io_map})", src, key)
    path = concept_file(concept)
    t = read_toml(path, what="actuation concept file")
    csrc = str(path)
    i = _mooring_drive(pkg, src, key)
    mooring = pkg.drives[i]
    base = {"name": mooring.name, "model": mooring.model, "joint": mooring.joint,
            "actuator": mooring.actuator, "spring": mooring.spring, "axis": "xyz"[mooring.axis],
            "side": int(mooring.side), "role": mooring.role, **mooring.signals}
    new = [_drive({**base, **d}, i + j, csrc) for j, d in enumerate(t.get("drives", []))]
    drives = pkg.drives[:i] + new + pkg.drives[i + 1:]
    constants = [_constant(c, j, csrc) for j, c in enumerate(t.get("constants", []))]
    sources = tuple((CONCEPT_DIR / f).resolve() for f in t["sources"])
    cable_edit = ()
    if concept == "cable":
        cable_edit = (pkg.coupled[0].joint, mooring.joint, mooring.actuator, mooring.spring)
    return dataclasses.replace(
        pkg, actuation=concept, drives=drives, constants=list(pkg.constants) + constants,
        plc_tasks=list(pkg.plc_tasks) + list(t["tasks"]),
        extra_sources=tuple(pkg.extra_sources) + sources,
        io_map=(CONCEPT_DIR / t["io_map"]).resolve(), cable_edit=cable_edit)
