"""The basin: a floating hull's hydrostatics, added mass, drag and waves (model scale)."""
