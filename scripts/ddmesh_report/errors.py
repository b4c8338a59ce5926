"""How report.py stops on bad input or a failed step: a message on stderr and an exit code."""
import sys


def fail(message, code=2):
    print(f"report.py: error: {message}", file=sys.stderr)
    sys.exit(code)
