"""`python -m testbench` runs the CLI."""

import sys

from testbench.cli import main

sys.exit(main())
