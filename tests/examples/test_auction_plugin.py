"""The external example plugin (examples/auction), installed as a third party would install it.

The test install (README, .ci/run) runs ``pip install '.[test]' ./examples/auction``.
"""

import json

import pytest

from egta_core.formats import load_game
from egta_core.testing import parametrize_with_checks
from tests.conftest import run_egta

try:
    from egta_auction import BestResponseDynamics, FirstPriceAuction
except ImportError:  # pragma: no cover - a broken test install, not a reason to skip
    pytest.fail("the example plugin is not installed: pip install ./examples/auction", pytrace=False)


def test_plugins_lists_it_with_its_distribution_and_version():
    plugins = {p["name"]: p for p in json.loads(run_egta("plugins", "--format", "json").stdout)["plugins"]}
    auction = plugins["auction"]
    assert auction["distribution"] == "egtakit-auction-example"
    assert auction["version"] == "0.1.0"
    assert auction["status"] == "ok"
    assert set(auction["provides"]) == {"domain:first-price-auction", "solver:best-response-dynamics"}


def test_domains_and_solvers_show_its_entries():
    assert "first-price-auction" in run_egta("domains").stdout
    assert "best-response-dynamics" in run_egta("solvers").stdout


def test_egta_game_builds_and_egta_solve_solves_its_metagame(tmp_path):
    out = tmp_path / "auction.json"
    run_egta("game", "first-price-auction", "--k", "1", "--steps-per-role", "2000", "--no-cache", "-o", str(out))
    game = load_game(out)
    assert game.shape == (4, 4) and game.strategies[0][2] == "shade-50"
    data = json.loads(run_egta("solve", str(out), "--solver", "best-response-dynamics", "--format", "json").stdout)
    (result,) = data["results"]
    assert result["converged"]
    # the Bayes-Nash equilibrium of two uniform bidders bids half the value
    assert result["equilibria"][0]["strategies"] == [[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 1.0, 0.0]]


def test_three_bidders_through_the_command(tmp_path):
    out = tmp_path / "three.json"
    run_egta(
        "game",
        "first-price-auction",
        "--k",
        "1",
        "--steps-per-role",
        "500",
        "--param",
        "bidders=3",
        "--no-cache",
        "-o",
        str(out),
    )
    assert load_game(out).shape == (4, 4, 4)


@parametrize_with_checks([FirstPriceAuction(), FirstPriceAuction(bidders=3), BestResponseDynamics()])
def test_the_conformance_kit_passes_on_it(plugin, check):
    check(plugin)
