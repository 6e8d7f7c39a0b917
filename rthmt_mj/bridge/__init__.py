"""The ADS bridge: the FEM drives a TwinCAT PLC over ADS (pyads), and the twin's PLC answers
ADS too, so the same numerical side runs against hardware or the twin."""
