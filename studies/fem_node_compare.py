"""Our nodal forces and masses against MoorDyn's for the same state (issue 33, item 1).

    python -m studies.fem_node_compare DECK [--period 5] [--amplitude 1] [--stop 5.25]
        [--hydro-directions node|element]

MoorDyn runs the ramped sine of ``rthmt fem stiffness`` (rthmt_mj.fem.moordyn_ref.node_state)
and stops after ``--stop`` periods; its node positions and velocities are put into our mesh
(the same nodes: the deck's own mesh) and our forces evaluated there
(rthmt_mj.fem.forces.force_components). Printed per force kind: the largest difference over
the nodes, relative to the largest MoorDyn value of that kind, and where it is; and the
difference of the summed force on the coupled points. MoorDyn's two line ends at a free point
are summed, as our node is one.

What it found (issue 33, MoorDyn 2.7.2): on the deep chain-wire-chain deck (studies/decks/
family/cwc_deep_600.txt) every kind agrees node by node (weight exactly, axial and seabed to
round-off and our C1 blends, drag and mass to the node-direction convention: MoorDyn takes a
node's direction from its two neighbours, ours each element half's own). The issue's
difference was not in the physics but in the reference: with the free points on the straight
anchor-fairlead line, as a user writes them, MoorDyn's static IC solve stopped far from the
equilibrium and said so only on the stdout the reference threw away; moordyn_ref now reads it
and refuses such a start (MAX_IC_RESIDUAL_M_S2).
"""
from __future__ import annotations

import argparse
import json

import numpy as np

from rthmt_mj.fem import moordyn_ref
from rthmt_mj.fem.forces import force_components
from rthmt_mj.fem.model import FIXED, HYDRO_DIRECTIONS
from rthmt_mj.fem.system import MooringSystem

KINDS = ("weight", "axial", "drag", "seabed", "force")


def node_map(ms: MooringSystem) -> list[list[int]]:
    """For each deck line (MoorDyn line), our node index of its nodes 0..N (end A to B)."""
    mesh = ms.mesh
    out: list[list[int]] = [[] for _ in ms.deck.lines]
    for chain in mesh.chains:
        pos = 0
        for j, rev in zip(chain.deck_lines, chain.reversed_):
            nseg = int(np.sum(mesh.deck_line_of_element[chain.elements] == j))
            nodes = list(chain.nodes[pos:pos + nseg + 1])
            out[j] = nodes[::-1] if rev else nodes
            pos += nseg
    return out


def compare(deck: str, period_s: float, amplitude_m: float, stop_periods: float,
            hydro_directions: str = "element") -> dict:
    ms = MooringSystem.from_moordyn(deck, hydro_directions=hydro_directions)
    statics = ms.initialize().reshape(-1, 3)
    md = moordyn_ref.node_state({"deck": deck, "x0": ms.coupled_x0.tolist(), "axis": "x",
                                 "amplitude_m": amplitude_m, "period_s": period_s,
                                 "stop_periods": stop_periods})
    nn = len(ms.X)
    X = np.zeros((nn, 3))
    V = np.zeros((nn, 3))
    theirs = {k: np.zeros((nn, 3)) for k in KINDS}
    mass = np.zeros((nn, 3, 3))
    for nodes, line in zip(node_map(ms), md["lines"]):
        pos, vel = np.array(line["pos"]), np.array(line["vel"])
        X[nodes] = pos
        V[nodes] = vel
        w, d, s, f = (np.array(line[k]) for k in ("weight", "drag", "seabed", "force"))
        np.add.at(theirs["weight"], nodes, w)
        np.add.at(theirs["drag"], nodes, d)
        np.add.at(theirs["seabed"], nodes, s)
        np.add.at(theirs["force"], nodes, f)
        np.add.at(theirs["axial"], nodes, f - w - d - s)
        np.add.at(mass, nodes, np.array(line["mass"]))
    ours = force_components(ms.evaluator, X, V)
    # the anchors' forces go nowhere (a fixed node has no equation); MoorDyn's seabed skips a
    # node exactly at the seabed, ours blends over +-SEABED_BLEND_M
    fixed = ms.mesh.kind == FIXED
    for k in KINDS:
        ours[k][fixed] = theirs[k][fixed] = 0.0
    rows = {}
    for k in KINDS:
        diff = ours[k] - theirs[k]
        scale = float(np.abs(theirs[k]).max()) or 1.0
        worst = int(np.unravel_index(np.abs(diff).argmax(), diff.shape)[0])
        rows[k] = {"max_abs_diff_N": float(np.abs(diff).max()), "moordyn_max_N": scale,
                   "rel": float(np.abs(diff).max()) / scale, "node": worst,
                   "sum_diff_N": diff.sum(axis=0).tolist()}
    dm = ours["mass"] - mass
    rows["mass"] = {"max_abs_diff_kg": float(np.abs(dm).max()),
                    "rel": float(np.abs(dm).max() / np.abs(mass).max()),
                    "node": int(np.unravel_index(np.abs(dm).argmax(), dm.shape)[0])}
    # the same away from the deck points (whose own mass MoorDyn's line-node outputs leave out)
    inner = ms.mesh.point_of_node < 0
    dmi = np.where(inner[:, None, None], dm, 0.0)
    rows["mass_inner"] = {"max_abs_diff_kg": float(np.abs(dmi).max()),
                          "rel": float(np.abs(dmi).max() / np.abs(mass[inner]).max()),
                          "node": int(np.unravel_index(np.abs(dmi).argmax(), dm.shape)[0])}
    cp = np.concatenate(ms.mesh.coupled_nodes)
    rows["coupled_force_diff_N"] = (ours["force"][cp] - theirs["force"][cp]).sum(axis=0).tolist()
    rows["coupled_force_moordyn_N"] = theirs["force"][cp].sum(axis=0).tolist()
    rows["time_s"] = md["time_s"]
    rows["ic_residual_m_s2"] = md["ic_residual_m_s2"]
    rows["statics_rel_diff"] = max(float(np.linalg.norm(np.subtract(a, b)) / np.linalg.norm(b))
                                   for a, b in zip(md["force0_N"], statics))
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("deck")
    ap.add_argument("--period", type=float, default=5.0)
    ap.add_argument("--amplitude", type=float, default=1.0)
    ap.add_argument("--stop", type=float, default=5.25, help="periods (5.25: peak velocity)")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--hydro-directions", choices=HYDRO_DIRECTIONS, default="element",
                    help="our FEM's drag and added-mass direction convention")
    a = ap.parse_args()
    rows = compare(a.deck, a.period, a.amplitude, a.stop, a.hydro_directions)
    if a.json:
        print(json.dumps(rows, indent=1))
        return
    print(f"{a.deck} at t = {rows['time_s']:.3f} s (T = {a.period} s, A = {a.amplitude} m)")
    for k in (*KINDS, "mass", "mass_inner"):
        r = rows[k]
        big = r.get("max_abs_diff_N", r.get("max_abs_diff_kg"))
        print(f"  {k:7s} max |ours - MoorDyn| {big:10.4g} ({100 * r['rel']:6.3f} % of MoorDyn's "
              f"largest) at node {r['node']}")
    print(f"  t = 0: MoorDyn's IC residual {rows['ic_residual_m_s2']} m/s2, its coupled forces "
          f"{100 * rows['statics_rel_diff']:.3f} % from our statics")
    print("  coupled points, summed force: ours - MoorDyn =",
          np.round(rows["coupled_force_diff_N"], 1), "of", np.round(rows["coupled_force_moordyn_N"], 1))


if __name__ == "__main__":
    main()
