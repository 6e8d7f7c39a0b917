"""The basin: a floating hull's hydrostatics, added mass, drag and waves (model scale), and
sea spectra (spectrum.py, JONSWAP). Imports config, scaling and errors only."""
