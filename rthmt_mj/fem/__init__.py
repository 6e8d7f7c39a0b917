"""The mooring FEM at full scale: MoorDyn decks, bar elements, statics, the implicit
integrator, K(iw), MoorDyn as a reference. Imports errors, config, scaling, progress,
diskcache and shipped only: never MuJoCo, the PLC or the loop."""
