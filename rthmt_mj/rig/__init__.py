"""The rig in MuJoCo: rig packages (package.py; where the shipped ones live: shipped.py),
model loading and named accessors, drives, friction, sensors, actuation concepts.
Imports water, config, inputs, shipped and errors; never the PLC, the FEM or the loop."""
