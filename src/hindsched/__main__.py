"""``python -m hindsched``."""

from hindsched.cli import main

raise SystemExit(main())
