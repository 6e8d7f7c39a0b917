"""Fill the on-disk caches the suite's runs read (the rigs' compiled PLC programs, numba's
FEM and hull kernels, the compiled PLC kernels, the filter and catenary caches) before the
test workers start.

The items are `rthmt warm`'s (rthmt_mj/warm.py). Run by tests/conftest.py once per parallel
session, in the controller, GROUPS side by side:
on a fresh clone every worker would otherwise compile the same rig PLC (15-20 s of CPU) and
kernels at once, and a test whose twin must be serving within the bridge's 30 s connect
timeout (tests/test_bridge.py) would wait for its own compile. A warm cache makes this a few
seconds of cache reads. Nothing here is asserted: the tests check the caches themselves.

    python tests/warm_caches.py GROUP
"""
from __future__ import annotations

import sys

# one process each, run at once; within a group in order (the hull's PLC is the dry rig's:
# a hit after rthmt_regular)
GROUPS = {
    "1dof": ["run:rthmt_regular", "run:rthmt_in_water", "kernel:dry", "kernel:hull"],
    "packages": ["plc:2dof", "plc:force", "plc:cable", "kernel:2dof"],
}


if __name__ == "__main__":
    from rthmt_mj.warm import warm

    warm(only=GROUPS[sys.argv[1]])
