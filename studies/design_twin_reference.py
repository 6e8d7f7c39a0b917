"""The reference tests/test_design_twin.py compares the design check's drive lines against:
a twin run's drive forces and I2t (studies/twin_drives.py) and the FEM stiffnesses the
design check's response used (the design cache's entries, so that the test needs no FEM).

    python -m studies.twin_drives rthmt_mj/scenarios/rthmt_in_water.toml /tmp/twin_in_water
    python -m studies.design_twin_reference rthmt_mj/scenarios/rthmt_in_water.toml /tmp/twin_in_water \
        tests/reference/design_twin_in_water.json
"""
import json
import os
import sys
import tempfile
from pathlib import Path


from studies.design_vs_twin import twin_values  # noqa: E402

from rthmt_mj.design.check import motion_lines  # noqa: E402
from rthmt_mj.design.mooring import FemMooring  # noqa: E402
from rthmt_mj.design.response import floater, forcing, respond  # noqa: E402
from rthmt_mj.scenario import load_scenario  # noqa: E402


def main(argv):
    scenario, twin_dir, out = argv[0], Path(argv[1]), Path(argv[2])
    s = load_scenario(scenario)
    with tempfile.TemporaryDirectory() as cache:
        os.environ["RTHMT_DESIGN_CACHE"] = cache
        fl = floater(s)
        rsp = respond(s, fl, forcing(s, fl), FemMooring(s), s.design.forcing_points)
        lines = {ln.quantity: ln.value for ln in motion_lines(s, rsp, "")}
        entries = {p.name: json.loads(p.read_text()) for p in Path(cache).glob("*.json")}
    twin = twin_values(s, twin_dir)[""]
    ref = {"scenario": scenario, "twin_run": "studies/twin_drives.py " + scenario,
           "twin": twin, "design_when_written": lines, "fem_cache": entries}
    out.write_text(json.dumps(ref, indent=1) + "\n")
    print(json.dumps({k: v for k, v in ref.items() if k != "fem_cache"}, indent=1))


if __name__ == "__main__":
    main(sys.argv[1:])
