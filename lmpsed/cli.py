"""The ``lmpsed`` command (filled in by the foundation work)."""
import sys


def main(argv=None):
    print("lmpsed: not yet", file=sys.stderr)
    return 1
