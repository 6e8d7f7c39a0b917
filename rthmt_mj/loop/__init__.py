"""The RTHMT loop: rig, PLC, link and FEM at their own rates, and the numerical reference."""
