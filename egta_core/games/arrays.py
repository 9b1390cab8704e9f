"""Array-level functions on cost tensors ``(|S_1|, ..., |S_N|, N)``.

:class:`~egta_core.games.metagame.MetaGame`'s methods, sampled games and the solvers' hot loops share them.

A leaf module (NumPy only), so every game module and solver may import it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from egta_core.errors import InvalidProfileError

PureProfile = tuple[int, ...]

#: Absolute tolerance used when deciding ties between costs.
DEFAULT_TOLERANCE = 1e-9  # relative to the game's cost range (cost_scale)


def deviation_costs(costs: np.ndarray, mixed: Sequence[np.ndarray]) -> list[np.ndarray]:
    """Deviation costs on raw arrays; see :meth:`MetaGame.deviation_costs`.

    ``mixed`` may also be a batch: entry ``i`` of shape ``(R, |S_i|)`` gives results
    of shape ``(R, |S_i|)``.
    """
    num_players = costs.ndim - 1
    batched = np.ndim(mixed[0]) == 2
    if num_players == 2:
        a, b = costs[..., 0], costs[..., 1]
        x, y = mixed
        if batched:
            return [y @ a.T, x @ b]
        return [a @ y, x @ b]
    if num_players == 1:  # nothing to average over: a player's deviation costs are its costs
        own = np.asarray(costs[..., 0], dtype=float)
        return [np.broadcast_to(own, np.shape(mixed[0])).copy() if batched else own.copy()]
    return [_others_contracted(costs[..., i], mixed, i, batched) for i in range(num_players)]


def pair_costs(costs: np.ndarray, mixed: Sequence[np.ndarray], i: int, j: int) -> np.ndarray:
    """Player ``i``'s cost of each of its strategies against each of player ``j``'s, every other player
    playing ``mixed``: shape ``(|S_i|, |S_j|)`` (the derivative of ``i``'s deviation costs in ``j``'s mixture)."""
    if i == j:
        raise ValueError("pair_costs needs two different players")
    table = costs[..., i]
    for k in range(costs.ndim - 2, -1, -1):  # the last axis first, so earlier axes keep their positions
        if k not in (i, j):
            table = np.tensordot(table, mixed[k], axes=([k], [0]))
    return table if i < j else table.T


def _others_contracted(own: np.ndarray, mixed: Sequence[np.ndarray], i: int, batched: bool) -> np.ndarray:
    """Player ``i``'s cost tensor ``own`` averaged over every other player's mixture, one axis at a time.

    Trailing axes (players after ``i``) are contracted from the back, leading ones from the front, each a
    matrix product — no einsum to plan (planning was 72 % of a 4-player replicator step) and no limit
    on the number of players. Batched: ``mixed[j]`` of shape ``(R, |S_j|)`` gives ``(R, |S_i|)``.
    """
    num_players = own.ndim
    tensor = np.asarray(own, dtype=float)
    has_batch = False
    for j in range(num_players - 1, i, -1):  # the last remaining axis is player j's
        x = np.asarray(mixed[j], dtype=float)
        if not batched:
            tensor = tensor @ x
        elif not has_batch:
            tensor = np.moveaxis(tensor @ x.T, -1, 0)  # (R, n_0, ..., n_{j-1})
            has_batch = True
        else:
            shape = tensor.shape[:-1]
            tensor = (tensor.reshape(len(x), -1, x.shape[1]) @ x[:, :, None]).reshape(shape)
    for j in range(i):  # the first remaining axis (after the batch) is player j's
        x = np.asarray(mixed[j], dtype=float)
        if not batched:
            tensor = x @ tensor.reshape(len(x), -1)
            tensor = tensor.reshape(own.shape[j + 1 : i + 1])
        elif not has_batch:
            tensor = (x @ tensor.reshape(x.shape[1], -1)).reshape((len(x), *own.shape[j + 1 : i + 1]))
            has_batch = True
        else:
            rest = tensor.shape[2:]
            tensor = (x[:, None, :] @ tensor.reshape(len(x), x.shape[1], -1)).reshape((len(x), *rest))
    if batched and not has_batch:  # a one-player game: nothing was averaged
        tensor = np.broadcast_to(tensor, (len(mixed[i]), *tensor.shape)).copy()
    return tensor


def cost_scale(costs: np.ndarray) -> float:
    """The game's cost range (largest minus smallest known cost), or 1.0 for a constant game.

    Every tolerance on costs or regrets is relative to it, so multiplying all costs by any
    positive factor (1e-10, 1e300) changes no answer.
    """
    finite = costs[np.isfinite(costs)]
    if finite.size == 0:
        return 1.0
    span = float(finite.max()) - float(finite.min())
    if not np.isfinite(span):  # near the float limit the range overflows; half of it does not
        span = float(finite.max() / 2 - finite.min() / 2)
    return span if span > 0 and np.isfinite(span) else 1.0


def pure_equilibrium_indices(
    costs: np.ndarray, tolerance: float = DEFAULT_TOLERANCE, *, scale: float | None = None
) -> tuple[np.ndarray, ...]:
    """Pure Nash equilibria of a complete cost tensor, as :func:`numpy.nonzero` returns them.

    Entry ``i`` holds player ``i``'s strategy in each equilibrium, row-major order.
    ``tolerance`` is relative to ``scale``, by default :func:`cost_scale` of ``costs`` (pass a
    game's cached :attr:`MetaGame.cost_scale` to skip recomputing it).
    """
    tolerance = tolerance * (cost_scale(costs) if scale is None else scale)
    num_players = costs.ndim - 1
    if num_players == 2:  # the common case, without the generic loop's overhead
        a, b = costs[..., 0], costs[..., 1]
        stable = a - a.min(axis=0) <= tolerance
        stable &= b - b.min(axis=1, keepdims=True) <= tolerance
        return np.nonzero(stable)
    stable = None
    for i in range(num_players):
        own = costs[..., i]
        ok = own - own.min(axis=i, keepdims=True) <= tolerance
        stable = ok if stable is None else stable & ok
    return np.nonzero(stable)


def pure_equilibria(costs: np.ndarray, tolerance: float = DEFAULT_TOLERANCE) -> list[PureProfile]:
    """All pure Nash equilibria of a complete cost tensor, row-major order."""
    return list(zip(*(index.tolist() for index in pure_equilibrium_indices(costs, tolerance)), strict=True))


def unilateral_deviations(profile: tuple[int, ...], shape: Sequence[int]) -> list[list[tuple[int, ...]]]:
    """For each player, every pure profile that differs from ``profile`` in that player's strategy only."""
    return [
        [profile[:i] + (s,) + profile[i + 1 :] for s in range(size) if s != profile[i]] for i, size in enumerate(shape)
    ]


def strategy_subsets(
    subsets: Sequence[Sequence[int | str]], strategies: Sequence[Sequence[str]], owners: Sequence[str], owner: str
) -> list[list[int]]:
    """Each owner's (player's or role's) subset of strategies as indices, checked, in the order given.

    ``subsets[i]`` holds indices or labels of ``strategies[i]``. Refused in one line naming the
    ``owner`` (``"player"`` or ``"role"``): a wrong number of subsets, an unknown label, an index out of
    range, an empty subset, a strategy chosen twice. Both kinds of game restrict through this.
    """
    if len(subsets) != len(strategies):
        raise InvalidProfileError(f"restrict needs one subset per {owner} ({len(strategies)})")
    indices = []
    for i, subset in enumerate(subsets):
        chosen = []
        for s in subset:
            if isinstance(s, str):
                if s not in strategies[i]:
                    raise InvalidProfileError(f"{owner} {owners[i]!r} has no strategy {s!r}")
                chosen.append(list(strategies[i]).index(s))
            else:
                if not 0 <= int(s) < len(strategies[i]):
                    raise InvalidProfileError(
                        f"{owner} {owners[i]!r}: strategy index {s} outside 0..{len(strategies[i]) - 1}"
                    )
                chosen.append(int(s))
        if not chosen:
            raise InvalidProfileError(f"{owner} {owners[i]!r} needs at least one strategy")
        if len(set(chosen)) != len(chosen):
            raise InvalidProfileError(f"{owner} {owners[i]!r}: a strategy is chosen twice")
        indices.append(chosen)
    return indices
