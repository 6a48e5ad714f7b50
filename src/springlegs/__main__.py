"""``python -m springlegs``: the command line (see :mod:`springlegs.cli`)."""

import sys

from .cli import main

sys.exit(main())
