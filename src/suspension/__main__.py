"""``python -m suspension`` runs the command line (see :mod:`suspension.cli`).

Python imports the package (``suspension/__init__.py``, which imports nothing: its names load
on first use) before this module runs, so a Ctrl-C while the command line and its numpy load
is caught here, as the console script ``suspension`` (:mod:`suspension_console`) catches it.
"""

import sys

try:
    from suspension.cli import main
except KeyboardInterrupt:  # Ctrl-C while the modules load: nothing started, nothing to resume
    from suspension_console import INTERRUPTED

    sys.stderr.write(INTERRUPTED)
    sys.exit(130)

sys.exit(main())
