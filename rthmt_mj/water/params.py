"""Parameters of the basin and of the hull's hydrodynamic coefficients, model scale, SI units.

The thesis gives the hull's draught, displacement and the sea states only; every coefficient
here is an assumption named beside it (DNV-RP-C205, "Environmental conditions and
environmental loads", is the source of the typical values). Each is a scenario key
(``water.*``).
"""
from __future__ import annotations

from dataclasses import dataclass

from ..config import field, non_negative, one_of, positive


@dataclass(frozen=True)
class WaterConfig:
    density_kg_per_m3: float = field(1000.0, check=positive, doc="basin: fresh water")
    # 300 m [assumption, docs/reference/rig-facts.md] / lambda 60
    depth_m: float = field(5.0, check=positive, doc="[assumption] 300 m full scale at lambda 60")
    # Morison coefficients, per member, on the member's submerged volume (added mass) and its
    # projected area (drag). Circular column: Ca = 1.0 (potential flow), Cd = 1.0 [DNV-RP-C205
    # 6.7, 6.9, rough cylinder at the basin's Reynolds numbers: assumption].
    column_ca: float = field(1.0, check=non_negative, doc="[DNV-RP-C205] circular cylinder")
    column_cd: float = field(1.0, check=non_negative, doc="[assumption] DNV-RP-C205 range")
    # Rectangular pontoon 0.3 m wide x 0.2 m high. Heave: flow normal to its width, a/b = 1.5:
    # 2D Ca ~ 1.36 on rho pi (w/2)^2 [DNV-RP-C205 table A-1], i.e. 1.6 on its volume.
    # Surge, broadside: normal to its height, a/b = 0.67: ~0.6 on its volume. Cd 2.0 for a
    # sharp-edged rectangle in both [DNV-RP-C205 table E-1]. Along its axis: none.
    pontoon_ca_heave: float = field(1.6, check=non_negative, doc="[DNV-RP-C205 table A-1]")
    pontoon_cd_heave: float = field(2.0, check=non_negative, doc="[DNV-RP-C205 table E-1]")
    pontoon_ca_surge: float = field(0.6, check=non_negative, doc="[DNV-RP-C205 table A-1]")
    pontoon_cd_surge: float = field(2.0, check=non_negative, doc="[DNV-RP-C205 table E-1]")
    # waves, head seas along +x; heights and periods at full scale, scaled by rthmt_mj.scaling
    waves: str = field("none", check=one_of("none", "regular", "jonswap"))
    wave_height_full_m: float = field(8.0, check=positive, doc="regular wave [assumption]")
    wave_period_full_s: float = field(12.0, check=positive, doc="regular wave [assumption]")
    hs_full_m: float = field(14.7, check=positive, doc="[table 4.2] ULS")
    tp_full_s: float = field(17.2, check=positive, doc="[table 4.2] ULS")
    jonswap_gamma: float = field(3.3, check=positive, doc="[assumption] DNV default")
    components: int = field(100, check=positive, doc="JONSWAP components (random phases from the seed)")
    waves_start_s: float = field(2.0, check=non_negative, doc="model time the waves start")
    ramp_s: float = field(10.0, check=non_negative, doc="smooth start of the waves")
    # Slow drift, Newman's approximation: F(t) = C 0.5 rho g B |A(t)|^2, A the complex wave
    # envelope at the hull, B its beam; C the drift force over that of a fully reflecting
    # wall [assumption: 0.1, small as for column-stabilised hulls in long waves].
    drift_coefficient: float = field(0.1, check=non_negative, doc="[assumption]")
