"""An actuation concept put onto a rig package (issue 18): ``rig.actuation = "force"`` or
``"cable"`` on any 1-DOF package with the thesis' PLC and I/O map (rigs/dry, rigs/hull, a
lab's copy), or on a package with the 2-DOF rig's PLC and I/O map (rigs/2dof, rthmt_mj/plc/
st_2dof), so that every scenario runs with every concept without a second copy of the
package. What a concept adds is data beside its ST (rthmt_mj/rigs/concepts/force/concept.toml,
cable.toml for the thesis' PLC; force_2dof.toml, cable_2dof.toml for st_2dof's): its programs
and tasks, its I/O map, each mooring drive's new keys (force) or the drives that replace it
(cable: a winch pair per axis, whose MJCF rthmt_mj/rig/cable_model.py puts in place of the
drive's; a drive entry's ``axis`` says which axis' mooring drive it replaces), and its PLC
constants.

rigs/force and rigs/cable are rigs/dry with the concept put on (rig.toml ``base``).
"""
from __future__ import annotations

import dataclasses
from pathlib import Path

from ..inputs import InputError, read_toml
from .package import CONCEPTS_DIR as CONCEPT_DIR
from .package import RIGS_DIR, RigPackage, _constant, _drive

THESIS_IO = (RIGS_DIR / "dry" / "plc" / "rig_io.toml").resolve()
PLC_2DOF = (RIGS_DIR / "2dof" / "plc").resolve()
IO_2DOF = PLC_2DOF / "rig_io.toml"
CONCEPTS = ("force", "cable")


def concept_file(concept: str, dof: int = 1) -> Path:
    """The concept's data file for the thesis' PLC (1-DOF) or the 2-DOF rig's (st_2dof)."""
    return CONCEPT_DIR / concept / ("concept.toml" if dof == 1 else f"concept_{dof}dof.toml")


def _mooring_drive(pkg: RigPackage, axis: int, source: str, key: str) -> int:
    found = [i for i, d in enumerate(pkg.drives) if d.role == "mooring" and d.axis == axis]
    if len(found) != 1 or pkg.drives[found[0]].model != "position":
        raise InputError(f"a concept replaces one position-controlled mooring drive per "
                         f"coupled axis; {pkg.name} has {len(found)} on its {'xyz'[axis]} axis",
                         source, key)
    return found[0]


def _same_io(pkg: RigPackage, io: Path) -> bool:
    return not pkg.extra_io_maps and (pkg.io_map.resolve() == io
                                      or read_toml(pkg.io_map) == read_toml(io))


def _check_plc(pkg: RigPackage, concept: str, src: str, key: str) -> None:
    """The concept's programs go onto the thesis' PLC (1-DOF) or st_2dof (2-DOF) only."""
    if pkg.dof == 1:
        if not _same_io(pkg, THESIS_IO):
            raise InputError(f"the {concept} concept's I/O map replaces appendix C's "
                             f"({THESIS_IO}); {pkg.name} has another ({pkg.io_map})", src, key)
        return
    if pkg.dof != 2 or pkg.plc_sources.resolve() != PLC_2DOF or pkg.extra_sources:
        raise InputError(f"the {concept} concept is built for 1-DOF packages with the thesis' "
                         f"PLC and 2-DOF packages with {PLC_2DOF}; {pkg.name} couples "
                         f"{pkg.dof} with {pkg.plc_sources}", src, key)
    if not _same_io(pkg, IO_2DOF):
        raise InputError(f"the {concept} concept's I/O map replaces the 2-DOF rig's "
                         f"({IO_2DOF}); {pkg.name} has another ({pkg.io_map})", src, key)


def _replaced_drives(pkg: RigPackage, entries: list, src: str, key: str, csrc: str):
    """(drives, cable edits): each coupled axis' mooring drive replaced by the concept's
    entries for that axis (an entry's ``axis``; without one, the 1-DOF files' entries are
    the one coupled axis')."""
    drives = list(pkg.drives)
    edits = []
    for c in pkg.coupled:
        i = _mooring_drive(pkg, c.axis, src, key)
        mooring = pkg.drives[i]
        base = {"name": mooring.name, "model": mooring.model, "joint": mooring.joint,
                "actuator": mooring.actuator, "spring": mooring.spring,
                "axis": "xyz"[mooring.axis], "side": int(mooring.side), "role": mooring.role,
                **mooring.signals}
        mine = [d for d in entries if d.get("axis", "xyz"[c.axis]) == "xyz"[c.axis]]
        j = drives.index(mooring)
        new = [_drive({**base, **d}, j + n, csrc) for n, d in enumerate(mine)]
        drives[j:j + 1] = new
        edits.append((c.joint, mooring.joint, mooring.actuator, mooring.spring,
                      tuple(d.name for d in new)))
    return drives, tuple(edits)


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
    _check_plc(pkg, concept, src, key)
    path = concept_file(concept, pkg.dof)
    t = read_toml(path, what="actuation concept file")
    csrc = str(path)
    drives, edits = _replaced_drives(pkg, t.get("drives", []), src, key, csrc)
    constants = [_constant(c, j, csrc) for j, c in enumerate(t.get("constants", []))]
    sources = tuple((path.parent / f).resolve() for f in t["sources"])
    cable_edit = edits if concept == "cable" else ()
    return dataclasses.replace(
        pkg, actuation=concept, drives=drives, constants=list(pkg.constants) + constants,
        plc_tasks=list(pkg.plc_tasks) + list(t["tasks"]),
        extra_sources=tuple(pkg.extra_sources) + sources,
        io_map=(path.parent / t["io_map"]).resolve(), cable_edit=cable_edit)
