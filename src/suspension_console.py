"""The ``suspension`` console script's entry, outside the package so that it imports nothing.

``import suspension`` loads numpy, scipy.linalg and the models (a second or two). The script
generated from ``[project.scripts]`` imports this module, whose :func:`main` imports the package
inside a ``try``: Ctrl-C while the modules load then ends with one line and exit status 130
(the shell's 128 + SIGINT) instead of a traceback. Once loaded, :func:`suspension.cli.main`
handles Ctrl-C itself.
"""

import sys

INTERRUPTED = "suspension: interrupted while loading; nothing was started\n"


def main() -> int:
    """Import the command line and run it; 130 if interrupted during the imports."""
    try:
        from suspension.cli import main as run
    except KeyboardInterrupt:
        sys.stderr.write(INTERRUPTED)
        return 130
    return run()


if __name__ == "__main__":
    sys.exit(main())
