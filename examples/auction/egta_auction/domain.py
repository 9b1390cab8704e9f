"""A first-price sealed-bid auction between N bidders, simulated by Monte Carlo.

Each auction draws every bidder's private value uniformly on [0, 1]; a bidder bids its
value shaded by its heuristic; the highest bid wins (ties to the lowest index) and pays
its bid. A bidder's *cost* is minus its surplus: ``-(value - bid)`` if it wins, else 0.

The state is one number, the index of the next auction. Auction ``t`` draws its values
from ``numpy.random.default_rng([seed, t])``, so every profile sees the same values
(common random numbers), results do not depend on how profiles are batched, and two
calls that together cover the same auctions add up to one call.
"""

import numpy as np

from egta_core import RoleSet
from egta_core.errors import EgtaError, UnknownNameError

#: Bidding heuristics: the fraction of its value a bidder bids.
HEURISTICS = {"truthful": 1.0, "shade-25": 0.75, "shade-50": 0.5, "shade-75": 0.25}


class AuctionSimulator:
    """Batch-first simulator: ``advance`` runs ``steps`` auctions from each state."""

    version = "first-price-auction/1"
    state_size = 1

    def __init__(self, bidders: int, seed: int) -> None:
        self.num_players = bidders
        self.seed = seed
        self.fractions = np.array(list(HEURISTICS.values()))

    def advance(self, states, roles, steps):
        """Run ``steps`` auctions from every state; costs are summed minus surpluses, ``(B, N)``."""
        states = np.asarray(states, dtype=float)
        roles = np.asarray(roles)
        if states.ndim != 2 or states.shape[1] != 1:
            raise EgtaError(f"auction states must have shape (B, 1), got {states.shape}")
        if roles.shape != (len(states), self.num_players):
            raise EgtaError(f"roles must have shape ({len(states)}, {self.num_players}), got {roles.shape}")
        if roles.size and (roles.min() < 0 or roles.max() >= len(self.fractions)):
            raise EgtaError(f"roles must be heuristic indices 0..{len(self.fractions) - 1}")
        costs = np.zeros((len(states), self.num_players))
        rounds = states[:, 0].astype(np.int64)
        fractions = self.fractions[roles]  # (B, N)
        players = np.arange(self.num_players)
        for step in range(int(steps)):
            for start in np.unique(rounds + step):
                rows = np.flatnonzero(rounds + step == start)
                values = np.random.default_rng([self.seed, int(start)]).random(self.num_players)
                bids = fractions[rows] * values
                winners = np.argmax(bids, axis=1)
                surplus = values[winners] - bids[np.arange(len(rows)), winners]
                costs[rows] -= (players[None, :] == winners[:, None]) * surplus[:, None]
        new_states = states.copy()
        new_states[:, 0] += int(steps)
        return new_states, costs


class FirstPriceAuction:
    """The first-price auction domain.

    Parameters
    ----------
    bidders : int
        Number of bidders (players), at least 2.
    seed : int
        Seed of the Monte Carlo values.
    """

    name = "first-price-auction"
    summary = "first-price sealed-bid auction, N bidders choosing bid-shading heuristics (Monte Carlo)"

    def __init__(self, **parameters) -> None:
        known = ("bidders", "seed")
        for key in parameters:
            if key not in known:
                raise UnknownNameError("parameter", key, known)
        try:
            bidders = int(parameters.get("bidders", 2))
            seed = int(parameters.get("seed", 0))
        except ValueError as error:
            raise EgtaError(f"first-price-auction: {error}") from None
        if bidders < 2:
            raise EgtaError(f"first-price-auction needs at least 2 bidders, got {bidders}")
        self.simulator = AuctionSimulator(bidders, seed)
        self.roles = RoleSet([list(HEURISTICS)] * bidders)
        self.players = tuple(f"bidder {i + 1}" for i in range(bidders))
        self.parameters = {"bidders": bidders, "seed": seed}

    def initial_state(self):
        """Auction 0."""
        return np.zeros(1)
