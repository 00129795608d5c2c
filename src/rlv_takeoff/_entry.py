"""The console script ``rlv-takeoff``: a Ctrl-C while the command line is still being imported,
or before its commands take over Ctrl-C, is one line and exit code 130, as it is later."""

import sys


def main() -> None:
    """Import the command line and run it."""
    try:
        from rlv_takeoff.cli.main import main as cli_main

        cli_main()
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        raise SystemExit(130) from None
