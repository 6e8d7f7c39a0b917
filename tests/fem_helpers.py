"""Shared pieces of the FEM tests: decks and reference runs."""
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DECKS = ROOT / "rthmt_mj" / "scenarios" / "decks"
TWO_LINE = DECKS / "asgard_b_2line.txt"
SIXTEEN_LINE = DECKS / "asgard_b_16line.txt"

SINGLE_LINE = """--------------------- MoorDyn Input File ------------------------------------
one homogeneous chain, anchor on the seabed (analytic catenary reference)
---------------------- LINE TYPES --------------------------------------------
TypeName   Diam    Mass/m     EA     BA/-zeta    EI    Cd     Ca     CdAx    CaAx
(name)     (m)     (kg/m)     (N)    (N-s/-)     (N-m^2) (-)  (-)    (-)     (-)
chain      0.142   367.5      1.7e9  -1.0        0     2.7    1.0    1.3     0.5
---------------------- POINTS --------------------------------
ID  Attachment  X       Y     Z      Mass   Volume  CdA    Ca
(#)   (-)       (m)     (m)   (m)    (kg)   (m^3)   (m^2)  (-)
1    Fixed      1307    0     -300   0      0       0      0
2    Coupled    50      0     -20    0      0       0      0
---------------------- LINES --------------------------------------
ID   LineType   AttachA  AttachB  UnstrLen  NumSegs  Outputs
(#)  (name)     (#)      (#)      (m)       (-)      (-)
1    chain      1        2        1340      70       -
---------------------- OPTIONS -----------------------------------------
0.001    dtM       - time step
{kbot}    kBot      - bottom stiffness (Pa/m)
3.0e5    cBot      - bottom damping (Pa-s/m)
300      WtrDpth   - water depth (m)
1025     rho
9.80665  g
------------------------- need this line -------------------------------------
"""
SINGLE_WEIGHT_N_PER_M = (367.5 - 1025 * np.pi / 4 * 0.142 ** 2) * 9.80665


def single_line_deck(tmp_path: Path, kbot: float = 3.0e6) -> Path:
    path = tmp_path / "single.txt"
    path.write_text(SINGLE_LINE.replace("{kbot}", f"{kbot:g}"))
    return path
