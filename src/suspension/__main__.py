"""``python -m suspension`` runs the command line (see :mod:`suspension.cli`).

Python imports the package (``suspension/__init__.py``: numpy, scipy.linalg, the models) before
this module runs, so only a Ctrl-C while the command line itself loads is caught here; the
console script ``suspension`` (:mod:`suspension_console`) catches one during every import.
"""

import sys

try:
    from suspension.cli import main
except KeyboardInterrupt:  # Ctrl-C while the modules load: nothing started, nothing to resume
    from suspension_console import INTERRUPTED

    sys.stderr.write(INTERRUPTED)
    sys.exit(130)

sys.exit(main())
