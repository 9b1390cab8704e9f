"""egtakit plugin: a first-price sealed-bid auction domain and best-response dynamics."""

from egta_auction.domain import FirstPriceAuction
from egta_auction.solver import BestResponseDynamics
from egta_core import hookimpl

__all__ = ["BestResponseDynamics", "FirstPriceAuction"]


@hookimpl
def egta_register_domains(registry):
    """Register the auction domain."""
    registry.add("first-price-auction", FirstPriceAuction)


@hookimpl
def egta_register_solvers(registry):
    """Register best-response dynamics."""
    registry.add("best-response-dynamics", BestResponseDynamics)
