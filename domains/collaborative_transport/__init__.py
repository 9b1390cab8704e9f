"""The paper's case study: two robots carry a rod past two humans (roles: leader, follower).

The domain class lives in :mod:`.domain`; importing this package imports nothing heavy
(``CollaborativeTransport`` is loaded on first access).
"""

from __future__ import annotations

from typing import Any

__all__ = ["CollaborativeTransport"]


def __getattr__(name: str) -> Any:
    if name == "CollaborativeTransport":
        from .domain import CollaborativeTransport

        return CollaborativeTransport
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
