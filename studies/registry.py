"""The registered studies (`rthmt study list`): every number, table and figure of README.md
and docs/ comes from one of these (rthmt_mj/study). ``fast``: the suite re-runs it and compares
its rendered blocks; ``code``: what its result depends on (a change there makes it stale,
`rthmt study check`)."""
from rthmt_mj.study import Study
from studies.fem_family_table import inputs as fem_family_inputs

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
    Study("fem_family_table", "studies.fem_family_table:run",
          "the FEM's K(iw) on the deck family against cached MoorDyn references (issue 33)",
          fast=False, inputs=fem_family_inputs(),
          code=("rthmt_mj/fem", "rthmt_mj/errors.py", "rthmt_mj/inputs.py",
                "rthmt_mj/diskcache.py", "studies/_common.py")),
    Study("fem_speed", "studies.fem_speed:run",
          "the FEM's speed against MoorDyn at equal accuracy, 16 lines x 70, the loop's step",
          fast=False, inputs=("rthmt_mj/scenarios/decks/asgard_b_16line.txt",),
          code=("rthmt_mj/fem", "rthmt_mj/errors.py", "rthmt_mj/inputs.py",
                "rthmt_mj/diskcache.py", "rthmt_mj/cli/fem.py", "rthmt_mj/link/model.py",
                "rthmt_mj/scaling.py", "studies/_common.py")),
]

# issue 30: the explanation docs' tables (actuation, compensation, design-check,
# optical-tracking), each rendered from its study
STUDIES += [
    Study("force_loop", "studies.force_loop_boundary:run",
          "the force concept's loop: the twin's boundary in Ki per floater, the linear model's, "
          "the load link's mode and the design rule's gains",
          fast=False, inputs=("rthmt_mj/scenarios/disturbance_rejection.toml",
                              "studies/hull.toml"),
          code=(*ENGINE, "studies/force_loop_tuning.py", "studies/__init__.py")),
    Study("actuation_dry", "studies.actuation_comparison:run_dry",
          "the three actuation concepts on the dry rig: qualification tests and a short "
          "regular-sea run, the Bode plot",
          fast=False, inputs=("rthmt_mj/scenarios/load_tracking.toml",
                              "rthmt_mj/scenarios/disturbance_rejection.toml",
                              "rthmt_mj/scenarios/rthmt_regular.toml", DECK_2LINE),
          code=(*ENGINE, "studies/__init__.py")),
    Study("compensation", "studies.compensation_study:run",
          "the delay compensators on the regular sea (J1, J2, J4, J1's parts) and the drive's "
          "identified lag",
          fast=False, inputs=("rthmt_mj/scenarios/rthmt_regular.toml",
                              "rthmt_mj/scenarios/drive_sine.toml", DECK_2LINE), code=ENGINE),
    Study("guard_margin", "studies.guard_margin:run",
          "the stability guard: its margin before the limit trip per runaway, false trips",
          fast=False, inputs=("rthmt_mj/scenarios/instability.toml",
                              "rthmt_mj/scenarios/rthmt_regular.toml",
                              "rthmt_mj/scenarios/rthmt_irregular.toml", DECK_2LINE),
          code=ENGINE),
    Study("design_shipped", "studies.design_shipped:run",
          "the design check of every shipped scenario: status, failing and warning lines",
          fast=False, code=ENGINE),  # every shipped scenario: ENGINE has rthmt_mj/scenarios
    Study("design_critical_mass", "studies.bisect_design:run",
          "the design check's critical mass against the twin's bisection at 2 ms",
          fast=False, inputs=("rthmt_mj/scenarios/rthmt_regular.toml", DECK_2LINE),
          code=ENGINE),
    Study("tracking_loop", "studies.tracking_loop:run",
          "the hull's RTHMT decay with the encoder and the optical tracker's variants",
          fast=False, inputs=("rthmt_mj/scenarios/rthmt_decay_in_water.toml",),
          code=(*ENGINE, "rthmt_mj/campaign/tracking_study.py")),
]
STUDIES += [
    Study("doc_keys", "studies.doc_keys:run",
          "the parameters the explanation docs name, with their values and sources",
          fast=True, code=("rthmt_mj/scenario", "rthmt_mj/scenarios", "rthmt_mj/rig/params.py",
                           "rthmt_mj/rig/actuation.py", "rthmt_mj/link", "studies/_common.py")),
]
STUDIES += [
    Study("design_vs_twin", "studies.design_vs_twin:run",
          "the design check's strokes, forces and I2t against the twin's run of the same sea",
          fast=False, inputs=("rthmt_mj/scenarios/rthmt_regular.toml",
                              "rthmt_mj/scenarios/rthmt_irregular.toml", DECK_2LINE),
          code=(*ENGINE, "studies/twin_drives.py")),
]
