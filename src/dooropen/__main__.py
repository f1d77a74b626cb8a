"""`python -m dooropen`: the command line."""

import sys

from dooropen.cli import main

sys.exit(main())
