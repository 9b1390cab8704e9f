"""``python -m egta_core`` runs the ``egta`` command."""

from egta_core.cli import main

raise SystemExit(main())
