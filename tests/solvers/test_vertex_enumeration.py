"""Vertex enumeration found batch by batch: the same equilibria whenever the vertices are matched."""

from __future__ import annotations

import numpy as np
import pytest

from egtakit_solvers.vertex_enumeration import Enumeration, extreme_equilibria


def _collect(enumeration):
    batches = list(enumeration.batches())
    if not batches:
        return []
    rows = np.concatenate([np.concatenate([x, y], axis=1) for x, y in batches])
    return rows


@pytest.mark.parametrize("seed", range(6))
def test_matching_after_every_slice_finds_each_equilibrium_once(seed):
    rng = np.random.default_rng([41, seed])
    for payoffs in (rng.normal(size=(8, 9, 2)), rng.integers(0, 3, size=(6, 6, 2)).astype(float)):
        a, b = payoffs[..., 0], payoffs[..., 1]
        at_end = _collect(Enumeration(a, b, every=None))
        often = _collect(Enumeration(a, b, every=0.0))  # after every slice of both walks
        default = _collect(Enumeration(a, b))
        for rows in (often, default):
            assert len(rows) == len(at_end)
            assert sorted(map(tuple, np.round(rows, 9))) == sorted(map(tuple, np.round(at_end, 9)))
        assert len({tuple(r) for r in np.round(often, 9)}) == len(often)  # no answer twice across batches


def test_slices_small_enough_to_match_many_times(monkeypatch):
    """With one basis per slice every batch holds a handful of vertices: the cross-batch pairing is exercised."""
    from egtakit_solvers import vertex_enumeration as ve

    payoffs = np.random.default_rng(9).normal(size=(6, 6, 2))
    reference, _, _ = extreme_equilibria(payoffs[..., 0], payoffs[..., 1])
    monkeypatch.setattr(ve, "SLICE", 1)
    enumeration = Enumeration(payoffs[..., 0], payoffs[..., 1], every=0.0)
    batches = list(enumeration.batches())
    assert len(batches) > 1 and enumeration.complete
    rows = np.concatenate([np.concatenate([x, y], axis=1) for x, y in batches])
    expected = np.array([np.concatenate(pair) for pair in reference])
    assert sorted(map(tuple, np.round(rows, 9))) == sorted(map(tuple, np.round(expected, 9)))


@pytest.mark.parametrize("tied", [False, True])
def test_sorted_pairing_of_many_vertices_equals_testing_every_pair(tied):
    """Above 4096 candidate pairs the simple vertices are paired by sorting their masks: same pairs as brute force."""
    from egtakit_solvers import vertex_enumeration as ve

    rng = np.random.default_rng(12)
    payoffs = rng.integers(0, 4, size=(11, 11, 2)).astype(float) if tied else rng.normal(size=(10, 10, 2))
    a, b = ve._rescale(payoffs[..., 0]), ve._rescale(payoffs[..., 1])
    m, n = a.shape
    found = []
    for polytope in (ve._Vertices(b, m, True, ve.MAX_BASES), ve._Vertices(a.T, n, False, ve.MAX_BASES)):
        while not polytope.walk.done:
            polytope.walk.advance(ve.SLICE)
        polytope.take_new()
        found.append(polytope.all()[1])
    labels_p, labels_q = found
    assert len(labels_p) * len(labels_q) > 4096
    assert tied == bool((labels_p.sum(axis=1) > m).any() or (labels_q.sum(axis=1) > n).any())  # rich ones too
    pairs = ve._matching_pairs(labels_p, labels_q, m, n)
    brute = np.argwhere((labels_p[:, None, :] | labels_q[None, :, :]).all(axis=2))
    assert sorted(map(tuple, pairs.tolist())) == sorted(map(tuple, brute.tolist()))


@pytest.mark.parametrize("seed", range(4))
def test_tableaux_by_pivoting_reach_the_bases_fresh_solves_reach(seed):
    """A waiting basis's tableau is its parent's after one pivot (fresh every REFRESH pivots): on tied-cost
    (degenerate) and random games the walk visits exactly the bases it visits solving every tableau afresh."""
    from egtakit_solvers import vertex_enumeration as ve

    rng = np.random.default_rng([52, seed])
    payoffs = rng.integers(0, 3, size=(8, 9, 2)).astype(float) if seed % 2 else rng.normal(size=(10, 10, 2))
    tight = ve._rescale(payoffs[..., 1])
    kept = ve._Walk(tight, ve.MAX_BASES)
    fresh = ve._Walk(tight, ve.MAX_BASES)
    fresh.ring, fresh.owner, fresh.depth = fresh.ring[:1], fresh.owner[:1], fresh.depth[:1]  # nothing fits
    fresh.max_slots = 1
    kept.ring, kept.owner, kept.depth = kept.ring[:8], kept.owner[:8], kept.depth[:8]  # small, so it must grow
    for walk in (kept, fresh):
        while not walk.done:
            walk.advance(8)
    assert kept.count == fresh.count > 100
    assert len(kept.owner) > 8 and len(fresh.owner) == 1  # the ring grew (its tableaux moved) / never held one
    assert set(kept.keys[: kept.count].tolist()) == set(fresh.keys[: fresh.count].tolist())
    order_kept, order_fresh = np.argsort(kept.keys[: kept.count]), np.argsort(fresh.keys[: fresh.count])
    np.testing.assert_allclose(kept.points[order_kept], fresh.points[order_fresh], rtol=0, atol=1e-12)
