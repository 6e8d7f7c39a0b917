"""MoorDyn decks as users have them (issue 14 item 5): a coupled body whose points move
rigidly with it (6 DOF), against the same deck written with coupled points."""
import math

import numpy as np
import pytest

from rthmt_mj.fem.bodies import rotation
from rthmt_mj.fem.deck import DeckError, read_deck
from rthmt_mj.fem.system import MooringSystem
from tests.fem_helpers import TWO_LINE


def _body_deck(tmp_path, body_xyz=(0.0, 0.0, 0.0), yaw_deg=0.0):
    """The 2-line deck with its two fairleads as points of one coupled body at ``body_xyz``,
    yawed by ``yaw_deg``: the points' body-frame coordinates are chosen so that at t = 0 they
    sit where the 2-line deck's coupled points are."""
    text = TWO_LINE.read_text().splitlines()
    out = []
    r = rotation(0.0, 0.0, math.radians(yaw_deg))
    for row in text:
        f = row.split()
        if row.startswith("---------------------- POINTS"):
            out += ["---------------------- BODIES ------------------------------------------",
                    "ID   Attachment  X0   Y0   Z0   r0   p0   y0   Mass  CG*  I*  Volume  CdA*  Ca*",
                    "(#)  (word)      (m)  (m)  (m)  (deg) (deg) (deg) (kg) (m) (kg-m^2) (m^3) (m^2) (-)",
                    f"1    Coupled     {body_xyz[0]} {body_xyz[1]} {body_xyz[2]} 0 0 {yaw_deg}"
                    "  0  0  0  0  0  0"]
        if len(f) >= 9 and f[1] == "Coupled":
            glob = np.array([float(v) for v in f[2:5]])
            rel = r.T @ (glob - np.array(body_xyz))
            row = f"{f[0]}  Body1  {rel[0]:.9f}  {rel[1]:.9f}  {rel[2]:.9f}  0 0 0 0"
        out.append(row)
    path = tmp_path / "body.txt"
    path.write_text("\n".join(out) + "\n")
    return path


def test_body_points_start_where_the_point_deck_has_them(tmp_path):
    deck = read_deck(_body_deck(tmp_path, (3.0, -2.0, 1.0), yaw_deg=30.0))
    ref = read_deck(TWO_LINE)
    for pid in (6, 12):
        assert deck.points[pid].body == 1 and deck.points[pid].kind == "coupled"
        np.testing.assert_allclose(deck.points[pid].position_m, ref.points[pid].position_m, atol=1e-6)


def test_body_statics_and_yaw_motion_match_the_point_deck(tmp_path):
    body = MooringSystem.from_moordyn(_body_deck(tmp_path))
    pts = MooringSystem.from_moordyn(TWO_LINE)
    assert body.n_dof == 6
    f6 = body.initialize_dof()
    fp = pts.initialize().reshape(-1, 3)
    np.testing.assert_allclose(f6[:3], fp.sum(axis=0), rtol=1e-9, atol=1e-3)
    # symmetric fairleads: no net moment at rest
    assert np.abs(f6[3:]).max() < 1e-3 * np.abs(fp).max() * 50
    # a yaw ramp: the body's points follow the rotation; the point deck driven by the same
    # rotated positions (by hand) gives the same line forces, and the moment is r x f
    dt, n, rate = 0.05, 40, math.radians(0.5)  # 0.5 deg/s yaw
    q = body.dof_x0.copy()
    qd = np.zeros(6)
    qd[5] = rate
    x0 = pts.coupled_x0.reshape(-1, 3)
    for i in range(n):
        t = i * dt
        f6 = body.step_dof(q, qd, t, dt)
        q = q + qd * dt
        c, s = math.cos(q[5]), math.sin(q[5])
        xe = x0 @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]).T
        ve = np.cross([0.0, 0.0, rate], xe)
        fp = pts.step((xe - ve * dt).ravel(), ve.ravel(), t, dt).reshape(-1, 3)
    np.testing.assert_allclose(f6[:3], fp.sum(axis=0), rtol=1e-6, atol=1.0)
    moment = np.cross(xe, fp).sum(axis=0)
    np.testing.assert_allclose(f6[3:], moment, rtol=1e-6, atol=10.0)
    assert f6[5] < 0  # the lines resist the yaw
    assert abs(f6[5]) > 1e5


def test_bad_bodies_are_clear_errors(tmp_path):
    path = _body_deck(tmp_path)
    text = path.read_text().replace("Body1", "Body7")
    bad = tmp_path / "bad.txt"
    bad.write_text(text)
    with pytest.raises(DeckError, match="Body7 is not defined in BODIES"):
        read_deck(bad)
    bad.write_text(path.read_text().replace("1    Coupled     0.0", "1    Free     0.0"))
    with pytest.raises(DeckError, match="not supported"):
        read_deck(bad)
