"""The Structured Text PLC twin: blark front end, the compiler to Python, runtime, I/O map,
TwinCAT project files, the scope (watch.py). The rigs' ST lives in their packages. Imports
errors and diskcache only: never MuJoCo, the FEM or a rig."""
