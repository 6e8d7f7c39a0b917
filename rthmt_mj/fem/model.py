"""Discretized mooring system: nodes, bar elements and their properties, from a Deck.

Every mooring line is a chain of deck lines joined at Free points, from its anchor (Fixed) to
its fairlead (Coupled). Nodes are numbered chain by chain, so the free degrees of freedom form
one banded system of half-bandwidth 5 (3 DOFs per node, neighbours only).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .deck import Deck, DeckError

FIXED, FREE, COUPLED = 0, 1, 2


class EndScatter:
    """The (nn, ne) 0/1 matrix that scatters element-end values to their nodes, as ``S @
    values``: a node's sum over the elements ending at it, as the sparse matrix it replaces
    summed them (0 + each value), without importing scipy.sparse (issue 22: 0.3-0.8 s of
    start-up)."""

    def __init__(self, nodes: np.ndarray, n_nodes: int):
        self.nodes = np.asarray(nodes, dtype=np.int64)
        self.n_nodes = n_nodes

    def __matmul__(self, values: np.ndarray) -> np.ndarray:
        return np.bincount(self.nodes, weights=np.asarray(values, dtype=float),
                           minlength=self.n_nodes)


@dataclass
class Chain:
    """One mooring line: deck lines in order from its first to its last end."""
    deck_lines: list[int]  # indices into deck.lines
    reversed_: list[bool]
    nodes: np.ndarray  # global node indices, first end to last end
    elements: np.ndarray  # global element indices, in order
    start_point: int
    end_point: int


@dataclass
class Mesh:
    X0: np.ndarray  # (nn, 3) initial node positions (straight line between the ends)
    kind: np.ndarray  # (nn,) FIXED/FREE/COUPLED
    point_of_node: np.ndarray  # (nn,) deck point id or -1
    a: np.ndarray
    b: np.ndarray
    L0: np.ndarray
    EA: np.ndarray
    BA: np.ndarray
    d: np.ndarray
    m: np.ndarray  # mass per length (kg/m)
    w: np.ndarray  # submerged weight per length (N/m)
    cdn: np.ndarray
    cdt: np.ndarray
    can: np.ndarray
    cat: np.ndarray
    deck_line_of_element: np.ndarray
    chains: list[Chain]
    coupled_points: list[int]  # deck point ids, deck order
    coupled_nodes: list[np.ndarray]  # node indices of each coupled point (one per chain end)
    node_mass: np.ndarray  # point masses (kg) on nodes
    node_volume: np.ndarray
    node_cda: np.ndarray
    node_ca: np.ndarray
    Sa: EndScatter  # (nn, ne) scatter of element end a
    Sb: EndScatter


def _chains(deck: Deck) -> list[tuple[list[int], list[bool]]]:
    """Group deck lines into chains through Free points of degree 2."""
    attached: dict[int, list[int]] = {pid: [] for pid in deck.points}
    for i, line in enumerate(deck.lines):
        attached[line.point_a].append(i)
        attached[line.point_b].append(i)
    for pid, lines in attached.items():
        point = deck.points[pid]
        if point.kind == "free" and len(lines) != 2 and lines:
            raise DeckError(deck.path, point.source_line,
                            f"free point {pid} joins {len(lines)} lines; only free points that "
                            "join two lines (in-line connections) are supported")
    used = [False] * len(deck.lines)
    chains = []
    # start at a fixed end if there is one, else at a coupled end
    for pass_kind in ("fixed", "coupled"):
        for i, line in enumerate(deck.lines):
            if used[i]:
                continue
            for start, rev in ((line.point_a, False), (line.point_b, True)):
                if deck.points[start].kind != pass_kind:
                    continue
                order, revs = [], []
                j, r = i, rev
                while True:
                    used[j] = True
                    order.append(j)
                    revs.append(r)
                    ln = deck.lines[j]
                    other = ln.point_a if r else ln.point_b
                    if deck.points[other].kind != "free":
                        break
                    nxt = [k for k in attached[other] if k != j]
                    if not nxt or used[nxt[0]]:
                        raise DeckError(deck.path, deck.points[other].source_line,
                                        f"free point {other} ends a line without another")
                    j = nxt[0]
                    r = deck.lines[j].point_b == other
                chains.append((order, revs))
                break
    for i, flag in enumerate(used):
        if not flag:
            raise DeckError(deck.path, deck.lines[i].source_line,
                            f"line {deck.lines[i].id} hangs between free points only")
    return chains


def build_mesh(deck: Deck, segments_scale: float = 1.0, elements_per_line: int | None = None
               ) -> Mesh:
    rho, g = deck.rho_kg_m3, deck.g_m_s2
    chain_specs = _chains(deck)
    X, kind, pnode = [], [], []
    el = {k: [] for k in ("a", "b", "L0", "EA", "BA", "d", "m", "w", "cdn", "cdt", "can", "cat", "dl")}
    chains: list[Chain] = []
    node_of_point: dict[int, list[int]] = {}
    node_mass, node_vol, node_cda, node_ca = [], [], [], []

    def add_node(pos, kd, pid):
        X.append(pos)
        kind.append(kd)
        pnode.append(pid)
        if pid >= 0:
            p = deck.points[pid]
            node_mass.append(p.mass_kg if kd == FREE else 0.0)
            node_vol.append(p.volume_m3 if kd == FREE else 0.0)
            node_cda.append(p.cda_m2 if kd == FREE else 0.0)
            node_ca.append(p.ca if kd == FREE else 0.0)
        else:
            node_mass.append(0.0)
            node_vol.append(0.0)
            node_cda.append(0.0)
            node_ca.append(0.0)
        return len(X) - 1

    kind_code = {"fixed": FIXED, "free": FREE, "coupled": COUPLED}
    for order, revs in chain_specs:
        total = sum(deck.lines[j].length_m for j in order)
        first = deck.lines[order[0]]
        start_pid = first.point_b if revs[0] else first.point_a
        nodes, elems = [], []
        start_node = add_node(np.array(deck.points[start_pid].position_m, float),
                              kind_code[deck.points[start_pid].kind], start_pid)
        node_of_point.setdefault(start_pid, []).append(start_node)
        nodes.append(start_node)
        prev = start_node
        for j, rev in zip(order, revs):
            line = deck.lines[j]
            lt = deck.line_types[line.line_type]
            pa, pb = (line.point_b, line.point_a) if rev else (line.point_a, line.point_b)
            if elements_per_line is not None:
                nseg = max(1, int(round(elements_per_line * line.length_m / total)))
            else:
                nseg = max(1, int(round(line.segments * segments_scale)))
            ra = np.array(deck.points[pa].position_m, float)
            rb = np.array(deck.points[pb].position_m, float)
            seg = line.length_m / nseg
            area = math.pi / 4 * lt.diameter_m ** 2
            ba = lt.ba_n_s
            if ba < 0:  # MoorDyn: -BA is a damping ratio of the segment's axial mode
                ba = -ba * seg * math.sqrt(lt.ea_n * lt.mass_per_m_kg)
            for k in range(1, nseg + 1):
                if k < nseg:
                    node = add_node(ra + (rb - ra) * k / nseg, FREE, -1)
                else:
                    pk = deck.points[pb].kind
                    node = add_node(rb.copy(), kind_code[pk], pb)
                    node_of_point.setdefault(pb, []).append(node)
                el["a"].append(prev)
                el["b"].append(node)
                el["L0"].append(seg)
                el["EA"].append(lt.ea_n)
                el["BA"].append(ba)
                el["d"].append(lt.diameter_m)
                el["m"].append(lt.mass_per_m_kg)
                el["w"].append((lt.mass_per_m_kg - rho * area) * g)
                el["cdn"].append(lt.cdn)
                el["cdt"].append(lt.cdt)
                el["can"].append(lt.can)
                el["cat"].append(lt.cat)
                el["dl"].append(j)
                elems.append(len(el["a"]) - 1)
                nodes.append(node)
                prev = node
        end_pid = pnode[nodes[-1]]
        chains.append(Chain(list(order), list(revs), np.array(nodes), np.array(elems),
                            start_pid, end_pid))
    # orient: a chain runs anchor -> fairlead where it has one of each
    coupled = [pid for pid, p in deck.points.items() if p.kind == "coupled"]
    for pid in coupled:
        if pid not in node_of_point:
            raise DeckError(deck.path, deck.points[pid].source_line,
                            f"coupled point {pid} has no line attached")
    nn = len(X)
    a = np.array(el["a"])
    b = np.array(el["b"])
    Sa, Sb = EndScatter(a, nn), EndScatter(b, nn)
    f = lambda k: np.array(el[k], dtype=float)  # noqa: E731
    return Mesh(np.array(X), np.array(kind), np.array(pnode), a, b, f("L0"), f("EA"), f("BA"),
                f("d"), f("m"), f("w"), f("cdn"), f("cdt"), f("can"), f("cat"),
                np.array(el["dl"]), chains, coupled,
                [np.array(node_of_point[p], dtype=int) for p in coupled],
                np.array(node_mass), np.array(node_vol), np.array(node_cda), np.array(node_ca),
                Sa, Sb)


HYDRO_DIRECTIONS = ("node", "element")


def hydro_direction_ends(mesh: Mesh, convention: str) -> tuple[np.ndarray, np.ndarray]:
    """The direction drag and added mass take at each element end, as two node indices per
    end: the direction at end k (0: a, 1: b) of element e is that of X[to[e, k]] -
    X[frm[e, k]] (each (ne, 2)).

    ``"node"`` (MoorDyn's, Line.cpp: the node's tangent q, its two neighbours' chord, at a
    line's end nodes its end segment's): both halves at a node inside a line take the
    direction from the node before to the node after; at a deck point (a line's end, an
    in-line connection such as a buoy) each half keeps its own element's direction, as each
    MoorDyn line's end node does. ``"element"``: each half its own element's direction."""
    if convention not in HYDRO_DIRECTIONS:
        raise ValueError(f"hydro_directions must be one of {HYDRO_DIRECTIONS}, got {convention!r}")
    a, b = mesh.a, mesh.b
    frm = np.stack([a, a], axis=1)
    to = np.stack([b, b], axis=1)
    if convention == "node":
        nn = len(mesh.X0)
        into = np.full(nn, -1)
        out = np.full(nn, -1)
        into[b] = np.arange(len(b))
        out[a] = np.arange(len(a))
        inner = (mesh.point_of_node < 0) & (into >= 0) & (out >= 0)
        for e in range(len(a)):
            if inner[a[e]]:
                frm[e, 0] = a[into[a[e]]]
            if inner[b[e]]:
                to[e, 1] = b[out[b[e]]]
    return frm, to
