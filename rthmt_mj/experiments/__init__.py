"""The dry-rig experiments of thesis ch. 8, each measured the way the thesis measured it."""
