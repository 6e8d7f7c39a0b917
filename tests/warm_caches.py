"""Fill the on-disk caches the suite's runs read (the rigs' compiled PLC programs, numba's
FEM and hull kernels, the compiled PLC kernels, the filter and catenary caches) before the
test workers start.

Run by tests/conftest.py once per parallel session, in the controller, GROUPS side by side:
on a fresh clone every worker would otherwise compile the same rig PLC (15-20 s of CPU) and
kernels at once, and a test whose twin must be serving within the bridge's 30 s connect
timeout (tests/test_bridge.py) would wait for its own compile. A warm cache makes this a few
seconds of cache reads. Nothing here is asserted: the tests check the caches themselves.

    python tests/warm_caches.py GROUP
"""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# one process each, run at once; within a group in order (the hull's PLC is the dry rig's:
# a hit after rthmt_regular)
GROUPS = {
    "1dof": ["run:rthmt_regular", "run:rthmt_in_water", "kernel:dry", "kernel:hull"],
    "packages": ["plc:2dof", "plc:force", "plc:cable", "kernel:2dof"],
}


def warm(item: str) -> None:
    kind, name = item.split(":")
    if kind == "run":  # a few cycles of the shipped scenario: its PLC, kernels and filters
        from rthmt_mj.loop.hybrid import HybridRun
        from rthmt_mj.scenario import load_scenario

        s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / f"{name}.toml",
                          ["duration_s=0.05", "reference.enabled=false"])
        HybridRun(s).run()
    else:  # the package's PLC, as the loop and rig check load it; kernel: its compiled PLC
        from rthmt_mj.loop.plc_setup import package_plc
        from rthmt_mj.rig.package import load_package, shipped

        package_plc(load_package(shipped(name)),
                    engine="compiled" if kind == "kernel" else "interpreted")


if __name__ == "__main__":
    for item in GROUPS[sys.argv[1]]:
        warm(item)
