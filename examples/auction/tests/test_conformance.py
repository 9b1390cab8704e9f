"""The plugin's own CI: egtakit's conformance kit over its domain and solver."""

from egta_auction import BestResponseDynamics, FirstPriceAuction

from egta_core.testing import parametrize_with_checks


@parametrize_with_checks([FirstPriceAuction(), FirstPriceAuction(bidders=3), BestResponseDynamics()])
def test_conformance(plugin, check):
    check(plugin)
