"""The ``egta`` command: ``main`` parses, dispatches to one module per subcommand, and maps errors to exit codes."""

from typing import TYPE_CHECKING

from egta_core._lazy import lazy_exports

__all__ = ["main"]
__getattr__, __dir__ = lazy_exports(__name__, {"main": "egta_core.cli.app"})

if TYPE_CHECKING:
    from egta_core.cli.app import main
