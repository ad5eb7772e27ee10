"""``python -m shcsnake.cli`` runs the command line."""

import sys

from shcsnake.cli import main

sys.exit(main())
