"""`python -m rthmt_mj.cli`: the `rthmt` command."""
import sys

from . import main

sys.exit(main())
