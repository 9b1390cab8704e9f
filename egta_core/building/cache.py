"""The profile cache: simulated profile costs, keyed by everything that changes them.

A key covers the domain's name, its parameters, the simulator's version, the start
state (its exact bytes), the steps per role and the profile's whole role schedule
(every player's role in every segment). Change any of them and the key changes, so a
stale entry is never reused. This module holds the in-memory cache; a persistent one
(SQLite) has the same two methods.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from typing import Any

import numpy as np


def _canonical(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _canonical(v) for k, v in sorted(value.items())}
    if isinstance(value, list | tuple):
        return [_canonical(v) for v in value]
    if isinstance(value, np.ndarray):
        return {"array": value.tolist(), "dtype": str(value.dtype)}
    if isinstance(value, float | np.floating):
        return repr(float(value))  # exact
    if isinstance(value, np.integer):
        return int(value)
    return value


def context_key(
    domain: str, parameters: Mapping[str, Any], version: str, state: np.ndarray, steps_per_role: int
) -> str:
    """Hash of everything but the role schedule (shared by all profiles of one build)."""
    payload = json.dumps(
        {
            "domain": domain,
            "parameters": _canonical(parameters),
            "version": version,
            "steps_per_role": int(steps_per_role),
        },
        sort_keys=True,
    ).encode()
    digest = hashlib.sha256(payload)
    digest.update(np.ascontiguousarray(state, dtype=np.float64).tobytes())
    return digest.hexdigest()


class MemoryCache:
    """An in-memory profile cache: ``(context key, role schedule) -> costs (N,)``."""

    def __init__(self) -> None:
        self._entries: dict[tuple[str, bytes], np.ndarray] = {}
        self.hits = 0
        self.misses = 0

    def get_many(self, context: str, schedules: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Look up ``schedules (P, k, N)``; returns ``(found (P,) bool, costs (P, N))``."""
        found = np.zeros(len(schedules), dtype=bool)
        costs = np.full((len(schedules), schedules.shape[-1]), np.nan)
        for p, schedule in enumerate(schedules):
            entry = self._entries.get((context, schedule.tobytes()))
            if entry is not None:
                found[p] = True
                costs[p] = entry
        self.hits += int(found.sum())
        self.misses += int((~found).sum())
        return found, costs

    def put_many(self, context: str, schedules: np.ndarray, costs: np.ndarray) -> None:
        """Store the costs of each schedule."""
        for schedule, cost in zip(schedules, costs, strict=True):
            self._entries[(context, schedule.tobytes())] = np.array(cost, dtype=float)

    def __len__(self) -> int:
        return len(self._entries)
