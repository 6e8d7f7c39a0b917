"""Linear models of the loop and the design check before the first run (`rthmt design`,
docs/explanation/design-check.md): the stability models (stability.py, stability_2dof.py), the mooring
at rig scale, the forced response. Imports the engine and the rooms below; never a procedure."""
