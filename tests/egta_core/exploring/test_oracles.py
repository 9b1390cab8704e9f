"""Oracles: the built-ins, a plugin's, and a lying one whose claims the loop does not trust."""

import sys
import types

import numpy as np
import pytest

from egta_core.errors import EgtaError, PluginBugError
from egta_core.exploring import ExhaustiveOracle, FunctionTable, ParametricOracle, double_oracle
from egta_core.games.metagame import MetaGame
from egta_core.plugins.hookspecs import hookimpl
from egta_core.plugins.host import PluginHost

RPS = np.array([[0, 1, -1], [-1, 0, 1], [1, -1, 0]], dtype=float)


def rps() -> MetaGame:
    return MetaGame(np.stack([-RPS, RPS], axis=-1))


def cournot(quantities):
    """Two firms, inverse demand 10 - Q, unit cost 1: cost = -profit; the equilibrium is q = 3 each."""
    q = np.array([x[0] for x in quantities])
    return -(q * (10.0 - q.sum()) - q)


def test_the_parametric_oracle_finds_the_cournot_equilibrium_of_a_continuous_game():
    table = FunctionTable(cournot, [[[0.0]], [[0.0]]], players=["firm 1", "firm 2"])
    run = double_oracle(table, epsilon=1e-6, oracle=ParametricOracle([(0.0, 10.0)]), max_iterations=40)
    assert run.stop == "converged" and not run.certified  # a local search certifies only what it found
    assert run.oracle == "parametric" and not run.exhaustive
    for player, mixed in enumerate(run.strategies):
        mean = sum(p * table.parameters(player, s)[0] for s, p in enumerate(mixed) if p > 0)
        assert mean == pytest.approx(3.0, abs=1e-3)
    assert run.regret <= 1e-6  # in the game over every strategy added
    assert table.simulations > run.cells  # the oracle's own search simulates too, counted apart


def test_the_parametric_oracle_is_reproducible_from_its_seed():
    def populations():
        table = FunctionTable(cournot, [[[5.0]], [[0.5]]])
        run = double_oracle(table, epsilon=1e-4, oracle=ParametricOracle([(0.0, 10.0)], restarts=2, seed=7))
        return [[tuple(table.parameters(i, s)) for s in pop] for i, pop in enumerate(run.populations)]

    assert populations() == populations()


def test_the_parametric_oracle_needs_an_open_table():
    with pytest.raises(EgtaError, match="open strategy set"):
        double_oracle(rps(), epsilon=1e-9, oracle=ParametricOracle([(0.0, 1.0)]))


def test_a_function_table_refuses_costs_of_the_wrong_shape_naming_it():
    table = FunctionTable(lambda x: np.zeros(3), [[[0.0]], [[0.0]]])
    with pytest.raises(EgtaError, match=r"shape \(3,\).*one cost per player, shape \(2,\)"):
        double_oracle(table, epsilon=1e-6, oracle=ParametricOracle([(0.0, 1.0)]))


class AlwaysFirst:
    """A lying oracle: it always proposes strategy 0, whatever it faces."""

    name = "always-first"
    exhaustive = False

    def best_response(self, table, player, mixed, population):
        return 0


def test_the_loop_measures_a_proposal_instead_of_trusting_the_oracle():
    run = double_oracle(rps(), epsilon=1e-9, oracle=AlwaysFirst())
    # its proposals gain nothing when measured, so the loop stops — but certifies nothing, and the answer's
    # regret in the whole game shows how far from an equilibrium it is
    assert run.stop == "converged" and not run.certified
    assert run.regret == pytest.approx(1.0)


def test_a_candidate_set_oracle_is_not_exhaustive_and_the_full_one_is():
    assert ExhaustiveOracle().exhaustive and not ExhaustiveOracle([[0, 1], [0, 1]]).exhaustive
    run = double_oracle(rps(), epsilon=1e-9, oracle=ExhaustiveOracle([[0, 1], [0, 1]]))
    # against 0 neither 0 nor 1 gains: the search stops at once — but the third strategy beats it
    assert run.populations == [[0], [0]] and run.stop == "converged" and not run.certified
    assert run.regret == pytest.approx(1.0)


def test_a_proposal_outside_the_table_is_refused_naming_the_oracle():
    class OffTheTable(AlwaysFirst):
        name = "off-the-table"

        def best_response(self, table, player, mixed, population):
            return 99

    with pytest.raises(EgtaError, match="oracle 'off-the-table' proposed strategy 99 for player 'P1'"):
        double_oracle(rps(), epsilon=1e-9, oracle=OffTheTable())


def _plugin(name, **functions):
    module = types.ModuleType(name)
    for key, value in functions.items():
        setattr(module, key, value)
    sys.modules[name] = module
    return module


def test_a_plugin_registers_an_oracle_the_loop_uses():
    @hookimpl
    def egta_register_oracles(registry):
        registry.add("always-first", AlwaysFirst, "always strategy 0")

    host = PluginHost(strict=True)
    info = host.register(_plugin("oracle_plugin", egta_register_oracles=egta_register_oracles), "oracle-plugin")
    assert info.provides == ["oracle:always-first"]
    oracle = host.oracle("always-first")
    assert double_oracle(rps(), epsilon=1e-9, oracle=oracle).oracle == "always-first"


def test_an_oracle_that_breaks_the_contract_is_the_plugins_bug():
    class NoFlag:
        name = "no-flag"

        def best_response(self, table, player, mixed, population):
            return 0

    @hookimpl
    def egta_register_oracles(registry):
        registry.add("no-flag", NoFlag, "lacks exhaustive")

    host = PluginHost(strict=True)
    host.register(_plugin("bad_oracle_plugin", egta_register_oracles=egta_register_oracles), "bad-oracle")
    with pytest.raises(PluginBugError, match=r"oracle .no-flag.*lacks exhaustive"):
        host.oracle("no-flag")


def test_the_built_in_oracles_are_registered_lazily():
    from egta_core.api import default_host

    host = default_host()
    assert {"exhaustive", "parametric"} <= set(host.oracles.names())
    assert host.oracle("exhaustive").exhaustive
