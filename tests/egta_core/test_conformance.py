"""The conformance kit run over every built-in solver and every built-in domain."""

import sys
from pathlib import Path

from egta_core.plugins.host import load_plugins
from egta_core.plugins.options import accepted_options
from egta_core.testing import parametrize_with_checks

HOST = load_plugins(strict=True)
SIMULATOR = Path(__file__).resolve().parents[1] / "data" / "external_simulator.py"
#: Iterative solvers run the checks at this budget (their defaults, up to 20,000 iterations per start, give
#: the same verdicts on the kit's small games and take seconds each); every check still runs on every solver.
CHECK_ITERATIONS = 2_000


def _solver(name: str):
    options = accepted_options(HOST.solvers.entry(name).load_factory())
    bounded = options is not None and "max_iterations" in options
    return HOST.solver(name, **({"max_iterations": CHECK_ITERATIONS} if bounded else {}))


BUILTIN_SOLVERS = [_solver(name) for name in HOST.solvers.names()]
BUILTIN_DOMAINS = [HOST.domain(name) for name in HOST.domains.names() if name != "json-lines"] + [
    HOST.domain("json-lines", command=f"{sys.executable} {SIMULATOR}")
]


@parametrize_with_checks(BUILTIN_SOLVERS + BUILTIN_DOMAINS)
def test_builtin_plugins_conform(plugin, check):
    check(plugin)


def test_every_builtin_solver_is_checked():
    assert sorted(s.name for s in BUILTIN_SOLVERS) == sorted(HOST.solvers.names())
