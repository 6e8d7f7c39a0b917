"""The engine: rig, PLC, link and FEM at their own rates (hybrid.py), what it records
(rows.py), the numerical reference, start-up and PLC constants, tracking in the loop.
Imports record, scenario and the rooms below; never a procedure, design or a server."""
