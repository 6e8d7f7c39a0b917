"""Run a scenario's twin through the public run API (rthmt_mj.run.run_file) with a tap on the
rig's PLC cycle that records each drive's motor force (MuJoCo's actuator_force, the force
rig/drive.py's I2t integrates) and its I2t state (Drive.theta), which the time series does
not carry. Writes drives.npz beside the run's time series.

    python -m studies.twin_drives rthmt_mj/scenarios/rthmt_regular.toml /tmp/twin_regular [KEY=VALUE ...]

The tap reads after each cycle; it changes nothing in the loop (the run's numbers are the
same as `rthmt run`'s).
"""
import sys
from pathlib import Path

import numpy as np

from rthmt_mj.rig.rig import Rig
from rthmt_mj.run import run_file
from rthmt_mj.run import Viewer


def main(argv):
    scenario, out = argv[0], Path(argv[1])
    rigs = {}  # per rig built (the preflight builds one too): the run's is the last
    cycle = Rig.cycle

    def tapped(self, cmd):
        inp = cycle(self, cmd)
        rows = rigs.setdefault(id(self), ([dr.name for dr in self.package.drives], []))[1]
        f = self.model.data.actuator_force
        rows.append((self.time_s, *[float(f[a]) for a in self.model.act_drive],
                     *[d.theta for d in self.drives]))
        return inp

    Rig.cycle = tapped
    try:
        _, summary = run_file(scenario, argv[2:], out_dir=out, report=False, viewer=Viewer())
    finally:
        Rig.cycle = cycle
    names, rows = list(rigs.values())[-1]
    a = np.asarray(rows, float)
    n = len(names)
    np.savez(out / "drives.npz", t_s=a[:, 0], force_n=a[:, 1:1 + n], theta=a[:, 1 + n:],
             names=np.array(names))
    print(summary.get("outcome"), summary.get("trip_cause"))


if __name__ == "__main__":
    main(sys.argv[1:])
