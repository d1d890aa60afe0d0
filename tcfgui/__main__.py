"""``python -m tcfgui``: the same entry point as the ``tcfgui`` command."""

import sys

from tcfgui.cli import main

sys.exit(main())
