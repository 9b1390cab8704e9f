"""The conformance kit run over every built-in solver and every built-in domain with a simulator."""

from egta_core.plugins import load_plugins
from egta_core.testing import parametrize_with_checks

HOST = load_plugins(strict=True)
BUILTIN_SOLVERS = [HOST.solver(name) for name in HOST.solvers.names()]
BUILTIN_DOMAINS = [HOST.domain(name) for name in HOST.domains.names() if name != "json-lines"]


@parametrize_with_checks(BUILTIN_SOLVERS + BUILTIN_DOMAINS)
def test_builtin_plugins_conform(plugin, check):
    check(plugin)
