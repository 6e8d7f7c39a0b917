"""The registered studies (`rthmt study list`): every number, table and figure of README.md
and docs/ comes from one of these (rthmt_mj/study). ``fast``: the suite re-runs it and compares
its rendered blocks; ``code``: what its result depends on (a change there makes it stale,
`rthmt study check`)."""
from rthmt_mj.study import Study

# the rooms a twin run goes through (the CLI, the bridge, benchmarks, campaigns do not change
# its numbers)
ENGINE = ("rthmt_mj/errors.py", "rthmt_mj/inputs.py", "rthmt_mj/config.py",
          "rthmt_mj/scaling.py", "rthmt_mj/guard.py", "rthmt_mj/shipped.py",
          "rthmt_mj/diskcache.py", "rthmt_mj/fem", "rthmt_mj/plc", "rthmt_mj/water",
          "rthmt_mj/rig", "rthmt_mj/link", "rthmt_mj/scenario", "rthmt_mj/record",
          "rthmt_mj/loop", "rthmt_mj/design", "rthmt_mj/procedures", "rthmt_mj/rigs",
          "rthmt_mj/scenarios", "rthmt_mj/run.py", "studies/_common.py")
DECK_2LINE = "rthmt_mj/scenarios/decks/asgard_b_2line.txt"

STUDIES = [
    Study("regular_run", "studies.regular_run:run",
          "the shipped regular-wave RTHMT run: J1-J5, J1's parts, the drive's lag, report.png",
          fast=True, inputs=("rthmt_mj/scenarios/rthmt_regular.toml", DECK_2LINE), code=ENGINE),
    Study("instability", "studies.instability_study:run",
          "the 2 kg carriage's runaway (thesis 8.1.2): trip, oscillation, growth",
          fast=True, inputs=("rthmt_mj/scenarios/instability.toml", DECK_2LINE), code=ENGINE),
    Study("stability_map", "studies.stability_map_study:run",
          "critical carriage mass against link latency: the twin's bisection and the model",
          fast=False, inputs=("rthmt_mj/scenarios/stability_map.toml", DECK_2LINE), code=ENGINE),
    Study("sled_map", "studies.sled_map:run",
          "a lab's own one-spring rig (tests/packages/sled): critical mass, twin and model",
          fast=False, inputs=("studies/sled_map.toml", DECK_2LINE),
          code=(*ENGINE, "tests/packages/sled")),
    Study("j1_leads", "studies.j1_leads:run",
          "J1 where the force may lead: the cable and force concepts, the compensated run",
          fast=False, inputs=("rthmt_mj/scenarios/rthmt_regular.toml", DECK_2LINE), code=ENGINE),
    Study("inwater_targets", "studies.inwater_targets:run",
          "issue 32's targets in water: decay damping and J4, the sea's J2 and J4 per surge "
          "chain, the design's mooring force, the force concept's held offset",
          fast=False, inputs=("rthmt_mj/scenarios/rthmt_decay_in_water.toml",
                              "rthmt_mj/scenarios/rthmt_in_water.toml", DECK_2LINE),
          code=(*ENGINE, "studies/design_vs_twin.py")),
    Study("calibrations", "studies.calibrations:run",
          "the calibrated keys, their targets (rthmt_mj/scenario/provenance.py)",
          fast=True, code=("rthmt_mj/scenario", "rthmt_mj/rig/params.py", "rthmt_mj/link",
                           "studies/_common.py")),
    Study("reference_files", "studies.reference_files:run",
          "the regression baselines and reference files of tests/reference/, what each guards",
          fast=True, code=("studies/_common.py",)),
    Study("validation", "studies.validation:run",
          "the validation matrix of docs/VALIDATION.md from the cases and the studies' results",
          fast=True, code=("studies/validation_cases.py", "studies/_common.py"),
          uses=("regular_run", "instability", "stability_map")),
]
