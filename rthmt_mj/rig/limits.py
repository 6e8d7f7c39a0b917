"""The floater's stroke limit per coupled degree of freedom (issue 37): the PLC's trip on the
floater's position along that axis, which the design check, the rig's checks and the ST's
constants read.

A DOF's limit is the scenario's ``rig.coupled.NAME.stroke_limit_m`` (NAME its DOF's name:
surge, sway, heave), else its package's ``[[coupled]] stroke_limit_m``, else the scenario's
rig-wide ``rig.surge_limit_m`` (the thesis' one carriage [5.2.3]).
"""
from __future__ import annotations

from .package import DOF_NAMES


def dof_name(coupled) -> str:
    """A [[coupled]] entry's DOF name (surge, sway, heave): its channels' and its keys'."""
    return DOF_NAMES[coupled.axis]


def stroke_limit(s, package, j: int) -> tuple[float, str]:
    """(metres, the key it comes from) of coupled DOF ``j``'s stroke limit (module
    docstring); the package's own key as ``coupled[j].stroke_limit_m``."""
    c = package.coupled[j]
    own = (getattr(s.rig, "coupled", {}) or {}).get(dof_name(c))
    if own is not None and own.stroke_limit_m is not None:
        return own.stroke_limit_m, f"rig.coupled.{dof_name(c)}.stroke_limit_m"
    if c.stroke_limit_m is not None:
        return c.stroke_limit_m, f"coupled[{j}].stroke_limit_m"
    return s.rig.surge_limit_m, "rig.surge_limit_m"


def stroke_limit_of_axis(s, package, axis: int) -> tuple[float, str]:
    """As stroke_limit, for the coupled DOF along FEM ``axis`` (0 x, 1 y, 2 z)."""
    return stroke_limit(s, package, [c.axis for c in package.coupled].index(axis))
