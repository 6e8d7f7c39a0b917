"""The scenario: its schema (one dataclass per section), loading (overrides, the rig package
and deck resolved) and checks, and the key listing. Imports config, fem/plc/water params,
rig, link and design's parameter classes: never the engine, a procedure or the CLI."""
from .checks import (DECAY_HOLD_S, MAX_DURATION_S, MAX_LINK_S, RANGES, check_name,
                     resolved)
from .load import load_scenario, with_package
from .schema import (DRY_KINDS, KINDS, QUALIFICATION_KINDS, DecayConfig, FEMConfig,
                     FrictionTestConfig, MapConfig, PulloutConfig, QualificationConfig,
                     ReferenceConfig, RTHMTConfig, ScaleConfig, Scenario, SineConfig,
                     StepConfig)

__all__ = ["DECAY_HOLD_S", "DRY_KINDS", "KINDS", "MAX_DURATION_S", "MAX_LINK_S",
           "QUALIFICATION_KINDS", "RANGES", "DecayConfig", "FEMConfig", "FrictionTestConfig",
           "MapConfig", "PulloutConfig", "QualificationConfig", "RTHMTConfig",
           "ReferenceConfig", "ScaleConfig", "Scenario", "SineConfig", "StepConfig",
           "check_name", "load_scenario", "resolved", "with_package"]
