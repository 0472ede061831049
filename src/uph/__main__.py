"""``python -m uph`` runs the ``uph`` command."""

import sys

from uph.cli import main

sys.exit(main())
