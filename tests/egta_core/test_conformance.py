"""The conformance kit run over every built-in solver and every built-in domain."""

import sys
from pathlib import Path

from egta_core.plugins import load_plugins
from egta_core.testing import parametrize_with_checks

HOST = load_plugins(strict=True)
SIMULATOR = Path(__file__).resolve().parents[1] / "data" / "external_simulator.py"
BUILTIN_SOLVERS = [HOST.solver(name) for name in HOST.solvers.names()]
BUILTIN_DOMAINS = [HOST.domain(name) for name in HOST.domains.names() if name != "json-lines"] + [
    HOST.domain("json-lines", command=f"{sys.executable} {SIMULATOR}")
]


@parametrize_with_checks(BUILTIN_SOLVERS + BUILTIN_DOMAINS)
def test_builtin_plugins_conform(plugin, check):
    check(plugin)
