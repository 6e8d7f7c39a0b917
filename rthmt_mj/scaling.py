"""Every scale factor between the rig (model scale) and the FEM (full scale) lives here.

The rig uses two Froude scales, as the thesis' PLC does (5.2.3, C.1): lambda = 30 for length and
lambda_F = 34 for force. Forces scale with lambda_F^3; time with sqrt(lambda) (Froude, length
scale); accelerations are equal at both scales for lambda; a mass seen through the force
scale therefore scales with lambda_F^3. The ST files that the real PLC runs carry the same two
numbers (scaleDisp, scaleForce); ``check_plc_scales`` keeps them in step with this module.
"""
from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Scales:
    length: float = 30.0  # scaleDisp [C.1, 5.2.3]
    force: float = 34.0  # scaleForce [C.1, 5.2.3]

    @property
    def time(self) -> float:
        return math.sqrt(self.length)

    def length_to_full(self, x_model_m: float) -> float:
        return x_model_m * self.length

    def length_to_model(self, x_full_m: float) -> float:
        return x_full_m / self.length

    def force_to_model(self, f_full_n: float) -> float:
        return f_full_n / self.force ** 3

    def force_to_full(self, f_model_n: float) -> float:
        return f_model_n * self.force ** 3

    def time_to_full(self, t_model_s: float) -> float:
        return t_model_s * self.time

    def time_to_model(self, t_full_s: float) -> float:
        return t_full_s / self.time

    def velocity_to_full(self, v_model_m_per_s: float) -> float:
        return v_model_m_per_s * self.length / self.time

    def stiffness_to_model(self, k_full_n_per_m: float) -> float:
        """A full-scale stiffness (N/m) as the rig feels it: force scale over length scale."""
        return k_full_n_per_m * self.length / self.force ** 3

    def mass_to_model(self, m_full_kg: float) -> float:
        """A full-scale mass seen through the force scale (accelerations scale by
        length / time^2 = 1)."""
        return m_full_kg * self.length / (self.force ** 3 * self.time ** 2)

    def damping_to_model(self, c_full_n_s_per_m: float) -> float:
        return c_full_n_s_per_m * self.length / (self.force ** 3 * self.time)


RIG = Scales()


def froude(length: float, density_ratio: float) -> Scales:
    """Froude scaling of a model in water of another density: forces scale with
    (rho_full / rho_model) lambda^3, so the force scale is lambda (rho ratio)^(1/3)."""
    return Scales(length=length, force=length * density_ratio ** (1.0 / 3.0))


def for_scenario(scenario) -> Scales:
    """The scales of a scenario's ``[scale]`` section (the dry rig's 30 / 34 by default)."""
    return Scales(length=scenario.scale.length, force=scenario.scale.force)


def check_plc_scales(plc, scales: Scales, symbols: dict) -> None:
    """The PLC's scales (the rig package's [scales] ``symbols``: length, force) must equal
    this module's."""
    disp = plc.read(symbols["length"])
    force = plc.read(symbols["force"])
    if abs(disp - scales.length) > 1e-12 or abs(force - scales.force) > 1e-12:
        raise ValueError(f"PLC scales ({symbols['length']}={disp}, {symbols['force']}={force}) differ from "
                         f"rthmt_mj.scaling ({scales.length}, {scales.force})")
