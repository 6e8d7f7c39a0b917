"""The link between the PLC and the FEM: its model (step, latency, jitter, drops, faults,
the sub-step path) and the one FEM coupling of N coupled DOFs that the loop uses. Imports
fem, config and scaling only."""
