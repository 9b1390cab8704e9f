"""The optional Gambit and QuantEcon adapters: scored by the core when installed, unsupported when not."""

import numpy as np
import pytest

from egta_core.games.metagame import MetaGame
from egta_core.plugins.host import load_plugins
from egta_core.solving import run_solver
from egtakit_solvers import external
from tests.conftest import chicken, prisoners_dilemma

HOST = load_plugins(strict=True)
NAMES = ["gambit-lcp", "gambit-enummixed", "gambit-ipa", "quantecon-lemke-howson"]


@pytest.mark.parametrize("name", NAMES)
def test_without_the_library_the_solver_is_unsupported_and_says_how_to_install(name, monkeypatch):
    monkeypatch.setattr(external, "_installed", lambda module: False)
    result = run_solver(HOST.solver(name), prisoners_dilemma())
    assert result.status == "unsupported" and "pip install 'egtakit[" in result.message


def test_gambit_adapters_agree_with_egtakit_and_minimise_costs():
    pytest.importorskip("pygambit")
    every = run_solver(HOST.solver("gambit-enummixed"), chicken(), time_limit=60)
    ours = run_solver(HOST.solver("vertex-enumeration"), chicken())
    key = sorted(tuple(np.round(np.concatenate(e.strategies), 6)) for e in every.equilibria)
    assert key == sorted(tuple(np.round(np.concatenate(e.strategies), 6)) for e in ours.equilibria)
    (one,) = run_solver(HOST.solver("gambit-lcp"), prisoners_dilemma(), time_limit=60).equilibria
    assert one.pure_profile() == (1, 1)  # defect: costs were turned into payoffs the right way round
    three = MetaGame(np.random.default_rng(0).normal(size=(3, 3, 3, 3)))
    result = run_solver(HOST.solver("gambit-ipa"), three, time_limit=60)
    assert result.equilibria and result.equilibria[0].regret <= 1e-6 * three.cost_scale


def test_quantecon_adapter():
    pytest.importorskip("quantecon")
    game = MetaGame(np.random.default_rng(2).normal(size=(6, 7, 2)))
    (e,) = run_solver(HOST.solver("quantecon-lemke-howson"), game, time_limit=60).equilibria
    assert e.regret <= 1e-9 * game.cost_scale
    (pd,) = run_solver(HOST.solver("quantecon-lemke-howson"), prisoners_dilemma(), time_limit=60).equilibria
    assert pd.pure_profile() == (1, 1)
