"""The springs of a rig package, each its own (issue 37), and the force they put on the floater.

A spring is the tendon of a ``[[drives]]`` entry: its stiffness and pre-elongation at home
are the drive's ``spring_stiffness_n_per_m`` / ``spring_preelongation_m`` in rig.toml, or
the scenario's ``rig.spring_stiffness_n_per_m`` / ``rig.spring_preelongation_m`` where the
package says nothing (the thesis' two alike springs [6]); ``spring_slack`` makes it a
tension spring that goes slack in compression (MuJoCo's dead-band spring length).

The force on the floater along an axis, as the rig's mooring actuation makes it (what the
PLC is asked to apply, ``force_achieved``): each spring pulls the floater towards the side
its drive sits on, ``side * tension``; an environmental drive's travel ``x - x0`` since
startRTHMT adds ``k (x - x0)`` along the axis whichever its side (its spring is stretched by
``side (x - x0)`` and pulls along ``side``), which is the wave's share, not the mooring's:

    F_mooring = sum_i side_i T_i  -  sum_(environmental i) k_i (x_i - x0_i)
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Spring:
    stiffness_n_per_m: float
    preelongation_m: float
    slack: bool  # no force in compression


def _first(*values):
    return next(v for v in values if v is not None)


def springs_of(package, rig_config) -> tuple:
    """One Spring per [[drives]] entry of ``package``, in its order: the scenario's
    ``rig.drives.NAME`` values over the package's over ``rig.spring_*``."""
    c = rig_config
    own = getattr(c, "drives", {}) or {}
    out = []
    for d in package.drives:
        o = own.get(d.name)
        out.append(Spring(
            _first(o and o.spring_stiffness_n_per_m, d.spring_stiffness_n_per_m,
                   c.spring_stiffness_n_per_m),
            _first(o and o.spring_preelongation_m, d.spring_preelongation_m,
                   c.spring_preelongation_m), d.spring_slack))
    return tuple(out)


def drive_limit(s, drive) -> tuple[float, str]:
    """(metres, the key it comes from) of ``drive``'s software limit: the scenario's
    ``rig.drives.NAME.software_limit_m``, else the scenario key its package names
    (``software_limit``; by role: drive.software_limit_left_m / _right_m)."""
    o = (getattr(s.rig, "drives", {}) or {}).get(drive.name)
    if o is not None and o.software_limit_m is not None:
        return o.software_limit_m, f"rig.drives.{drive.name}.software_limit_m"
    section, _, name = drive.limit_key.partition(".")
    return float(getattr(getattr(s, section), name)), drive.limit_key


def tension_n(spring: Spring, length_m: float, rest_m: float) -> float:
    """The spring's tension at ``length_m`` (rest length ``rest_m``); slack: never below 0."""
    t = spring.stiffness_n_per_m * (length_m - rest_m)
    return max(t, 0.0) if spring.slack else t


@dataclass(frozen=True)
class AxisForce:
    """The terms of F_mooring along one axis (module docstring): per drive on it, its index,
    side, and, for an environmental drive, its spring's stiffness (0 for a mooring drive)."""
    terms: tuple  # (drive index, side, k_env)

    def of(self, tensions, positions_m, zeros_m) -> float:
        """F_mooring from the springs' tensions (or force rings' readings), the drives'
        positions and their positions at startRTHMT (``zeros_m``; None: 0)."""
        f = 0.0
        for i, side, k_env in self.terms:
            f += side * tensions[i]
            if k_env:
                f -= k_env * (positions_m[i] - (zeros_m[i] if zeros_m is not None else 0.0))
        return f


def axis_force(package, springs, axis: int) -> AxisForce:
    """The AxisForce of ``package``'s drives along ``axis`` (0 x, 1 y, 2 z)."""
    return AxisForce(tuple((i, d.side, springs[i].stiffness_n_per_m if d.role == "environmental"
                            else 0.0) for i, d in enumerate(package.drives) if d.axis == axis))


def net_stiffness_n_per_m(package, springs, axis: int, springs_only: bool = False) -> float:
    """The springs' stiffness on the floater along ``axis`` with the drives held: their sum.
    ``springs_only``: leave out a forcer's load link and a winch's line (drives of model
    "force" or "winch"), which are not springs a position drive acts through."""
    return sum(s.stiffness_n_per_m for s, d in zip(springs, package.drives)
               if d.axis == axis and not (springs_only and d.model != "position"))


def environmental_drive(package, axis: int = 0):
    """(index, DriveSpec) of the first environmental drive along ``axis`` (None: the rig has no
    wave maker on it)."""
    return next(((i, d) for i, d in enumerate(package.drives)
                 if d.axis == axis and d.role == "environmental"), None)


def environmental_stiffness_n_per_m(package, springs, axis: int = 0) -> float:
    """The stiffness of the environmental drive's spring along ``axis`` (0: none)."""
    found = environmental_drive(package, axis)
    return springs[found[0]].stiffness_n_per_m if found else 0.0

