"""``python -m ftc_ros.native``: build the compiled plant step next to its source (see build.py)."""

import sys

from .build import build

if __name__ == "__main__":
    try:
        path = build(verbose="-v" in sys.argv)
    except RuntimeError as exc:
        print(f"ftc_ros.native: not built, the plant integrates in numpy: {exc}", file=sys.stderr)
        sys.exit(0 if "--optional" in sys.argv else 1)
    print(f"ftc_ros.native: built {path}", file=sys.stderr)
