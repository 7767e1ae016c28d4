"""The evaluation tables of docs/sections/ho.md from committed runs and bounds.

    python docs/data/ho-2026-12-17/room.py DIR [DIR ...] [--baseline reactive]
        [--unproven skip|lower|best] [--by none|instance|failures]

The same as ``hindsched compare DIR ...`` (``hindsched.experiments.compare``, which
documents the pairing and the columns); kept so that the commands quoted beside each
table in the docs still run. Run from a clone with the package installed, or with
``PYTHONPATH=src``.
"""

from __future__ import annotations

import sys

from hindsched.cli import main

if __name__ == "__main__":
    sys.exit(main(["compare", *sys.argv[1:]]))
