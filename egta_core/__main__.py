"""``python -m egta_core`` runs the ``egta`` command."""

from egta_core.cli.app import main

raise SystemExit(main())
