"""Write the FEM's deck family (issue 33): MoorDyn decks the FEM is checked against MoorDyn on.

    python -m studies.decks.make_family_decks          # writes studies/decks/family/*.txt

Decks (full scale, SI; three lines at 0/120/240 deg unless said; fairleads 50 m from the
centre, 20 m below the surface):

* ``cwc_deep_600``: the issue-33 deck: 600 m water, chain-wire-chain, 800 m bottom chain,
  820 m wire, 100 m top chain in 4 segments, BA/-zeta = -1, no seabed friction;
* ``cwc_300`` and ``cwc_1000``: the same make-up scaled to 300 m and 1000 m of water;
* ``taut_poly_200``: taut polyester (200 m water, short chain ends);
* ``chain_shallow_50``: an all-chain catenary in 50 m of water;
* ``buoyed_300``: chain-wire-chain with a buoy (a free point with volume) on the wire.

Line properties [assumption: typical offshore catalogue values, MoorPy's conventions]:
studless chain of nominal d: Diam 1.8 d (volume-equivalent), Mass/m 19.9e3 d^2 kg/m,
EA 0.854e11 d^2 N; six-strand wire: Diam 0.8 d, Mass/m 4.0e3 d^2, EA 4.0e10 d^2;
polyester: Diam 0.86 d, Mass/m 0.797e3 d^2, EA 2.5e9 d^2 (about 15 times MoorPy's
minimum breaking load 170.5e6 d^2, a static-to-quasi-static stiffness). Cd / CdAx / Ca / CaAx:
chain 2.4 / 1.15 / 1.0 / 0.5, wire 1.2 / 0.008 / 1.0 / 0.0, polyester 2.1 / 0.4 / 1.0 / 0.15
(MoorPy's line-property defaults on the volume-equivalent diameter).

The free points' positions in the deck are our static equilibrium's (MoorDyn starts its
initial-condition solve from them); the generator checks our statics against MoorPy's.
"""
from __future__ import annotations

import math
from pathlib import Path

OUT = Path(__file__).resolve().parent / "family"
RHO, G = 1025.0, 9.80665
FAIRLEAD_R, FAIRLEAD_Z = 50.0, -20.0


def chain(d):
    return dict(diam=1.8 * d, mass=19.9e3 * d * d, ea=0.854e11 * d * d, cd=2.4, ca=1.0,
                cdax=1.15, caax=0.5)


def wire(d):
    return dict(diam=0.8 * d, mass=4.0e3 * d * d, ea=4.0e10 * d * d, cd=1.2, ca=1.0,
                cdax=0.008, caax=0.0)


def polyester(d):
    return dict(diam=0.86 * d, mass=0.797e3 * d * d, ea=2.5e9 * d * d, cd=2.1, ca=1.0,
                cdax=0.4, caax=0.15)


# name: depth, anchor radius (or target_h_N: the anchor radius that gives this horizontal
# fairlead pretension in our statics), [(type name, props, length, segments)], buoy (index of the free
# point after that many segments, volume m^3, mass kg) or None, options
FAMILY = {
    "cwc_deep_600": dict(depth=600.0, anchor_r=1500.0, lines=[
        ("bottom_chain", chain(0.12), 800.0, 20), ("wire", wire(0.10), 820.0, 20),
        ("top_chain", chain(0.12), 100.0, 4)]),
    "cwc_300": dict(depth=300.0, anchor_r=900.0, target_h_N=3.0e5, lines=[
        ("bottom_chain", chain(0.12), 500.0, 25), ("wire", wire(0.10), 410.0, 20),
        ("top_chain", chain(0.12), 60.0, 3)]),
    "cwc_1000": dict(depth=1000.0, anchor_r=2200.0, lines=[
        ("bottom_chain", chain(0.14), 1000.0, 20), ("wire", wire(0.12), 1400.0, 28),
        ("top_chain", chain(0.14), 150.0, 5)]),
    "taut_poly_200": dict(depth=200.0, anchor_r=450.0, target_h_N=5.0e5, lines=[
        ("bottom_chain", chain(0.10), 40.0, 4), ("polyester", polyester(0.16), 400.0, 20),
        ("top_chain", chain(0.10), 20.0, 2)]),
    "chain_shallow_50": dict(depth=50.0, anchor_r=500.0, target_h_N=1.0e5, lines=[
        ("chain", chain(0.10), 480.0, 24)]),
    "buoyed_300": dict(depth=300.0, anchor_r=900.0, lines=[
        ("bottom_chain", chain(0.12), 400.0, 20), ("wire", wire(0.10), 250.0, 10),
        ("wire", wire(0.10), 250.0, 10), ("top_chain", chain(0.12), 60.0, 3)],
        buoy=(2, 30.0, 5000.0)),
}


def deck_text(name: str, spec: dict, free_xyz: dict | None = None) -> str:
    """The MoorDyn deck; ``free_xyz``: (line k, point j) -> (x, y, z) of the free points."""
    depth = spec["depth"]
    types = {}
    for tname, p, _, _ in spec["lines"]:
        types[tname] = p
    out = ["--------------------- MoorDyn Input File ------------------------------------",
           f"{name}: FEM deck family (issue 33), written by studies/decks/make_family_decks.py",
           "---------------------- LINE TYPES --------------------------------------------",
           "TypeName  Diam  Mass/m  EA  BA/-zeta  EI  Cd  Ca  CdAx  CaAx",
           "(name)  (m)  (kg/m)  (N)  (N-s/-)  (-)  (-)  (-)  (-)  (-)"]
    for tname, p in types.items():
        out.append(f"{tname}  {p['diam']:.5g}  {p['mass']:.6g}  {p['ea']:.6g}  -1.0  0  "
                   f"{p['cd']:g}  {p['ca']:g}  {p['cdax']:g}  {p['caax']:g}")
    out += ["---------------------- POINTS --------------------------------",
            "ID  Attachment  X  Y  Z  Mass  Volume  CdA  Ca",
            "(#)  (-)  (m)  (m)  (m)  (kg)  (m^3)  (m2)  (-)"]
    lines_rows = []
    pid = 0
    nseg_lines = len(spec["lines"])
    buoy = spec.get("buoy")
    total = sum(L for _, _, L, _ in spec["lines"])
    for k in range(3):
        head = math.radians(120.0 * k)
        c, s = math.cos(head), math.sin(head)
        ids = []
        along = 0.0
        for j in range(nseg_lines + 1):
            pid += 1
            ids.append(pid)
            if j == 0:
                r, z, kind = spec["anchor_r"], -depth, "Fixed"
            elif j == nseg_lines:
                r, z, kind = FAIRLEAD_R, FAIRLEAD_Z, "Coupled"
            else:
                along += spec["lines"][j - 1][2]
                f = along / total
                r = spec["anchor_r"] + (FAIRLEAD_R - spec["anchor_r"]) * f
                z = -depth + (FAIRLEAD_Z + depth) * f
                kind = "Free"
            x, y = r * c, r * s
            if free_xyz and (k, j) in free_xyz:
                # a grounded point sinks into the seabed spring by millimetres; the deck
                # reader refuses a point below the seabed
                x, y, z = free_xyz[(k, j)]
                z = max(z, -depth)
            mass = vol = 0.0
            if buoy and kind == "Free" and j == buoy[0]:
                vol, mass = buoy[1], buoy[2]
            out.append(f"{pid}  {kind}  {x:.4f}  {y:.4f}  {z:.4f}  {mass:g}  {vol:g}  0  0")
        for j, (tname, _, L, n) in enumerate(spec["lines"]):
            lines_rows.append((tname, ids[j], ids[j + 1], L, n))
    out += ["---------------------- LINES --------------------------------------",
            "ID  LineType  AttachA  AttachB  UnstrLen  NumSegs  Outputs",
            "(#)  (name)  (#)  (#)  (m)  (-)  (-)"]
    for i, (tname, a, b, L, n) in enumerate(lines_rows, 1):
        out.append(f"{i}  {tname}  {a}  {b}  {L:g}  {n}  -")
    out += ["---------------------- OPTIONS -----------------------------------------",
            "0.0005  dtM  - MoorDyn time step (s)",
            "3.0e6  kBot  - bottom stiffness (Pa/m)",
            "3.0e5  cBot  - bottom damping (Pa-s/m)",
            f"{depth:g}  WtrDpth  - water depth (m)",
            f"{RHO:g}  rho  - water density (kg/m^3)",
            f"{G:g}  g  - gravity (m/s^2)",
            "------------------------- need this line -------------------------------------"]
    return "\n".join(out) + "\n"


def _equilibrium_points(path: Path, spec: dict) -> dict:
    """Our static equilibrium's free-point positions, keyed as deck_text wants them."""
    from rthmt_mj.fem.system import MooringSystem

    ms = MooringSystem.from_moordyn(path)
    ms.initialize()
    pos = {}
    nper = len(spec["lines"]) + 1
    for pid, nodes in _point_nodes(ms).items():
        k, j = divmod(pid - 1, nper)
        if 0 < j < nper - 1:
            pos[(k, j)] = tuple(float(v) for v in ms.X[nodes])
    return pos


def _point_nodes(ms) -> dict:
    out = {}
    for n, pid in enumerate(ms.mesh.point_of_node):
        if pid >= 0:
            out.setdefault(int(pid), n)
    return out


def _horizontal_pretension(path: Path) -> float:
    from rthmt_mj.fem.system import MooringSystem

    ms = MooringSystem.from_moordyn(path)
    return float(abs(ms.initialize().reshape(-1, 3)[0, 0]))


def _anchor_for(name: str, spec: dict, path: Path) -> float:
    """Bisection on the anchor radius for the target horizontal pretension, from the deck's
    anchor_r (slack: below the target) to the lines' whole length."""
    lo, hi = spec["anchor_r"], FAIRLEAD_R + sum(L for _, _, L, _ in spec["lines"])
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        path.write_text(deck_text(name, dict(spec, anchor_r=mid)))
        try:
            h = _horizontal_pretension(path)
        except Exception:  # too taut to solve: shorter span
            h = float("inf")
        lo, hi = (mid, hi) if h < spec["target_h_N"] else (lo, mid)
        if hi - lo < 0.05:
            break
    return round(0.5 * (lo + hi), 1)


def write_all(out_dir: Path = OUT) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, spec in FAMILY.items():
        path = out_dir / f"{name}.txt"
        if "target_h_N" in spec:
            spec = dict(spec, anchor_r=_anchor_for(name, spec, path))
        path.write_text(deck_text(name, spec))
        path.write_text(deck_text(name, spec, _equilibrium_points(path, spec)))
        paths.append(path)
        print("wrote", path)
    return paths


if __name__ == "__main__":
    write_all()
