"""The hardware path: the FEM as the numerical side of a real or twin PLC over ADS (pyads),
the twin's ADS and QTM servers, and their attachment to a twin run (attach.py). Imports the
rooms below it (fem, plc, rig, link, scaling); never run, a campaign or the CLI."""
