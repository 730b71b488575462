"""``python -m xabslc agents.xabsl -i out.dat``."""

import sys

from .cli import main

sys.exit(main())
