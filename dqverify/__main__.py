"""``python -m dqverify``: the command line."""
import sys

from dqverify.cli.main import main

sys.exit(main())
