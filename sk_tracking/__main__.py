"""``python -m sk_tracking <subcommand>``: offline tools (see ``--help``)."""
import sys

from sk_tracking.cli import main

sys.exit(main())
