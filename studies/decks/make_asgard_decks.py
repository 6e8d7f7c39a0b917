"""Write the Asgard B MoorDyn decks from thesis appendix B (run from the repository root).

    python scenarios/decks/make_asgard_decks.py

Line make-up (tables B.3, B.4; connection plates left out as in the simplified RIFLEX model of
thesis 4.3), anchor -> fairlead: bottom chain 700 m + 300 m, wire 180 m, connection chain
120 m, platform chain 40 m. Choices where the thesis is silent, each marked in the deck:
* water depth 300 m and fairleads 20 m below the surface (docs/reference/rig-facts.md);
* EA: studless chain 0.854e11 d^2 N (d in m); spiral-strand wire 2.0e9 N (steel area 0.6 pi
  d^2/4 at 175 GPa);
* Diam is MoorDyn's volume-equivalent diameter (MoorDyn's and MoorPy's convention: buoyancy and
  added mass act on pi Diam^2 / 4): the steel area that gives table B.4's weight in water,
  A = w / ((rho_steel - rho) g) with rho_steel 7850 kg/m^3 [assumption: all-steel lines]. This
  gives 1.80 d_nominal for the bottom chain (MoorPy's studless-chain dvol_dnom is 1.80), 1.81 and
  1.86 for the connection and platform chains and 0.85 for the wire (a strand has voids);
* Mass/m = w / g + rho A, so MoorDyn's submerged weight (m - rho pi Diam^2/4) g equals table B.4's
  weight in water exactly;
* Cd and CdAx rescaled by d_nominal / Diam so the drag per metre, 0.5 rho Cd d |v| v, is table
  B.4's on the nominal diameter (B.4's Cd refer to it, as DNV's and RIFLEX's do);
* added mass Ca 1.0, CaAx 0.5 on chain, 1.0 / 0.0 on wire, on the volume-equivalent diameter
  (MoorPy's values); BA as a damping ratio -1.0;
* seabed friction coefficient 0.6 (thesis 4.3, the RIFLEX model's), as FrictionCoefficient, and
  MoorDyn's FricDamp so that MoorDyn's friction is the same regularized Coulomb law as ours:
  MoorDyn applies min(mu FricDamp v, mu F_n) per node, ours mu F_n min(v / v0, 1) with
  v0 = 0.01 m/s (rthmt_mj.fem.forces.Environment); the two agree on the grounded chain's nodes
  when FricDamp = F_n / v0 with F_n its weight in water per node, w * SEG_LENGTH. With MoorDyn's
  default FricDamp (200) its friction is about 120 N s/m per node: none at all (measured: the
  dynamic stiffness with and without FrictionCoefficient differs by < 0.3 %);
* 16-line layout: anchors from table B.2; the fairleads' body-frame coordinates come with no
  stated frame orientation, so each fairlead sits on the ray to its anchor at the table's
  'horizontal distance from fairlead', which reproduces the table's headings and distances;
  each line's first bottom chain length is adjusted so that its pretension matches table B.5.
"""
from __future__ import annotations

import math
from pathlib import Path

from rthmt_mj.shipped import DECKS_DIR

ROOT = Path(__file__).resolve().parents[2]  # the checkout: tests/reference is written there

RHO, G = 1025.0, 9.80665
RHO_STEEL = 7850.0  # kg/m^3, for the volume-equivalent diameter
FRICTION = 0.6  # seabed friction coefficient (thesis 4.3)
FRICTION_VELOCITY = 0.01  # m/s, our regularization (rthmt_mj.fem.forces.Environment)
DEPTH, FAIRLEAD_Z = 300.0, -20.0
TYPES = {  # name: d (m), weight in water (N/m), EA (N), Cdn, Cdt, Ca, CaAx
    "bottom_chain": (0.142, 3445.3, 0.854e11 * 0.142 ** 2, 2.7, 1.3, 1.0, 0.5),
    "wire": (0.156, 917.3, 2.0e9, 1.33, 0.1, 1.0, 0.0),
    "connection_chain": (0.142, 3462.1, 0.854e11 * 0.142 ** 2, 3.4, 1.6, 1.0, 0.5),
    "platform_chain": (0.142, 3662.3, 0.854e11 * 0.142 ** 2, 4.4, 2.1, 1.0, 0.5),
}
MAKEUP = [("bottom_chain", 700.0), ("bottom_chain", 300.0), ("wire", 180.0),
          ("connection_chain", 120.0), ("platform_chain", 40.0)]
SEG_LENGTH = 1340.0 / 70  # about 70 elements per line (thesis 4.1: converged from 70)

TABLE_B2 = [  # heading, horizontal distance from fairlead, anchor northing, easting
    (182.5, 1255.40, -1322.01, -53.11), (187.5, 1256.20, -1314.13, -165.36),
    (192.5, 1253.90, -1292.69, -275.88), (197.5, 1258.70, -1267.74, -385.97),
    (262.5, 1249.90, -170.36, -1306.56), (267.5, 1244.40, -58.51, -1311.76),
    (272.5, 1250.50, 53.41, -1318.00), (277.5, 1262.00, 166.64, -1319.00),
    (342.5, 1248.40, 1258.36, -377.57), (347.5, 1266.80, 1305.43, -273.31),
    (352.5, 1258.70, 1316.47, -160.33), (357.5, 1268.60, 1334.76, -48.38),
    (82.5, 865.90, 120.24, 925.85), (87.5, 863.10, 41.87, 930.83),
    (92.5, 861.10, -36.43, 928.97), (97.5, 861.80, -114.40, 922.22),
]
TABLE_B5_KN = [2300, 2300, 2350, 2350, 2100, 2100, 2100, 2100,
               2300, 2300, 2300, 2300, 2300, 2300, 2300, 2300]


def fric_damp() -> float:
    """MoorDyn's FricDamp matching our regularized friction on a bottom-chain node."""
    return TYPES["bottom_chain"][1] * SEG_LENGTH / FRICTION_VELOCITY


def volume_diameter(w: float) -> float:
    """Volume-equivalent diameter (m) of an all-steel line of weight in water ``w`` (N/m)."""
    return math.sqrt(4.0 / math.pi * w / ((RHO_STEEL - RHO) * G))


def mass_per_m(d_vol: float, w: float) -> float:
    """Mass per metre (kg/m) whose weight in water on ``d_vol`` is ``w`` (N/m)."""
    return w / G + RHO * math.pi / 4 * d_vol * d_vol


def moordyn_type(d_nom: float, w: float, cdn: float, cdt: float) -> tuple[float, float, float, float]:
    """(Diam, Mass/m, Cd, CdAx) for MoorDyn from the nominal diameter and table B.4."""
    d_vol = volume_diameter(w)
    scale = d_nom / d_vol
    return d_vol, mass_per_m(d_vol, w), cdn * scale, cdt * scale


def deck_text(title: str, lines: list[tuple[tuple, tuple, list]], extra_options: str = "",
              free_positions: dict[int, tuple] | None = None) -> str:
    """lines: (anchor xyz, fairlead xyz, [(type, length), ...]); free_positions: point id ->
    position (from a statics solution), else on the straight line."""
    out = ["--------------------- MoorDyn Input File ------------------------------------",
           title,
           "---------------------- LINE TYPES --------------------------------------------",
           "TypeName          Diam    Mass/m    EA         BA/-zeta  EI   Cd    Ca    CdAx  CaAx",
           "(name)            (m)     (kg/m)    (N)        (N-s/-)   (-)  (-)   (-)   (-)   (-)"]
    for name, (d, w, ea, cdn, cdt, ca, caax) in TYPES.items():
        dv, mass, cd, cdax = moordyn_type(d, w, cdn, cdt)
        out.append(f"{name:<17} {dv:<7.4f} {mass:<9.2f} {ea:<10.4g} -1.0      0    "
                   f"{cd:<6.4f} {ca:<5} {cdax:<6.4f} {caax}")
    out += ["---------------------- POINTS --------------------------------",
            "ID  Attachment  X         Y         Z        Mass  Volume  CdA  Ca",
            "(#) (-)         (m)       (m)       (m)      (kg)  (m^3)   (m2) (-)"]
    pid, lid = 1, 1
    line_rows = []
    for anchor, fairlead, segs in lines:
        total = sum(length for _, length in segs)
        ids = [pid]
        out.append(f"{pid:<3} Fixed       {anchor[0]:<9.2f} {anchor[1]:<9.2f} {anchor[2]:<8.1f} 0     0       0    0")
        pid += 1
        s = 0.0
        for _, length in segs[:-1]:
            s += length
            f = s / total
            p = [anchor[k] + f * (fairlead[k] - anchor[k]) for k in range(3)]
            if free_positions and pid in free_positions:
                p = free_positions[pid]
            out.append(f"{pid:<3} Free        {p[0]:<9.2f} {p[1]:<9.2f} {p[2]:<8.1f} 0     0       0    0")
            ids.append(pid)
            pid += 1
        out.append(f"{pid:<3} Coupled     {fairlead[0]:<9.2f} {fairlead[1]:<9.2f} {fairlead[2]:<8.1f} 0     0       0    0")
        ids.append(pid)
        pid += 1
        for k, (name, length) in enumerate(segs):
            nseg = max(1, round(length / SEG_LENGTH))
            line_rows.append(f"{lid:<4} {name:<17} {ids[k]:<7} {ids[k + 1]:<7} {length:<9.2f} {nseg:<7} -")
            lid += 1
    out += ["---------------------- LINES --------------------------------------",
            "ID   LineType          AttachA  AttachB  UnstrLen  NumSegs  Outputs",
            "(#)  (name)            (#)      (#)      (m)       (-)      (-)"]
    out += line_rows
    out += ["---------------------- OPTIONS -----------------------------------------",
            "0.001    dtM        - MoorDyn time step (s); a hint for our FEM",
            "3.0e6    kBot       - bottom stiffness (Pa/m)",
            "3.0e5    cBot       - bottom damping (Pa-s/m)",
            f"{FRICTION:<8} FrictionCoefficient - seabed friction (thesis 4.3)",
            f"{fric_damp():<8.3g} FricDamp   - MoorDyn's friction slope: node weight / 0.01 m/s "
            "(our regularization; make_asgard_decks.py)",
            f"{DEPTH:<8} WtrDpth    - water depth (m) [assumption, docs/reference/rig-facts.md]",
            f"{RHO:<8} rho        - water density (kg/m^3)",
            f"{G:<8} g          - gravity (m/s^2)"]
    if extra_options:
        out.append(extra_options)
    out.append("------------------------- need this line -------------------------------------")
    return "\n".join(out) + "\n"


def two_line() -> str:
    lines = []
    for sign in (+1, -1):
        fair = (sign * 50.0, 0.0, FAIRLEAD_Z)
        anchor = (sign * (50.0 + 1257.0), 0.0, -DEPTH)
        lines.append((anchor, fair, MAKEUP))
    return with_static_free_points(
        "Asgard B simplified: two chain-wire-chain lines along x (thesis 4.3, app. B)", lines)


def _pretension(anchor, fair, segs) -> float:
    from rthmt_mj.fem.deck import read_deck
    from rthmt_mj.fem.system import MooringSystem
    import tempfile

    text = deck_text("tuning", [(anchor, fair, segs)])
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as fh:
        fh.write(text)
    ms = MooringSystem(read_deck(fh.name))
    ms.initialize()
    Path(fh.name).unlink()
    return float(ms.fairlead_tensions()[0])


def sixteen_line() -> str:
    lines = []
    for (_heading, dist, north, east), target_kn in zip(TABLE_B2, TABLE_B5_KN):
        x, y = east, north  # x east, y north
        r = math.hypot(x, y)
        ux, uy = x / r, y / r
        rf = r - dist
        fair = (rf * ux, rf * uy, FAIRLEAD_Z)
        anchor = (x, y, -DEPTH)
        # first bottom chain length so that the pretension matches table B.5 (secant)
        target = target_kn * 1e3
        def pret(l1, anchor=anchor, fair=fair):
            segs = [("bottom_chain", l1)] + MAKEUP[1:]
            return _pretension(anchor, fair, segs)
        a = dist - 640.0 + 100.0
        b = a - 20.0
        fa, fb = pret(a) - target, pret(b) - target
        for _ in range(12):
            c = b - fb * (b - a) / (fb - fa)
            a, fa = b, fb
            b, fb = c, pret(c) - target
            if abs(fb) < 0.5e3:
                break
        lines.append((anchor, fair, [("bottom_chain", round(b, 2))] + MAKEUP[1:]))
    return with_static_free_points(
        "Asgard B as built: 16 chain-wire-chain lines (thesis table B.2, B.5)", lines)


def with_static_free_points(title: str, lines) -> str:
    """Deck text whose free points sit at their static equilibrium (a good start for any
    solver: MoorDyn's own initial-condition relaxation starts from them)."""
    from rthmt_mj.fem.deck import read_deck
    from rthmt_mj.fem.system import MooringSystem
    import tempfile

    text = deck_text(title, lines)
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as fh:
        fh.write(text)
    ms = MooringSystem(read_deck(fh.name))
    ms.initialize()
    Path(fh.name).unlink()
    positions = {}
    for node, pid in enumerate(ms.mesh.point_of_node):
        if pid >= 0 and ms.mesh.kind[node] == 1:
            positions[int(pid)] = tuple(float(v) for v in ms.X[node])
    return deck_text(title, lines, free_positions=positions)


if __name__ == "__main__":
    here = DECKS_DIR
    (here / "asgard_b_2line.txt").write_text(two_line())
    (here / "asgard_b_16line.txt").write_text(sixteen_line())
    print("wrote", here / "asgard_b_2line.txt", here / "asgard_b_16line.txt")
