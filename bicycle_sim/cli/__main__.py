"""``python -m bicycle_sim.cli``: the ``bicycle_sim`` command."""

import sys

from bicycle_sim.cli import main

sys.exit(main())
