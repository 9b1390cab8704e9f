"""numba's ``njit`` when numba is installed (the ``fast`` extra) and not disabled, else a no-op decorator.

Compiled code in egtakit (the transport kernel, Lemke–Howson's pivoting) is written so the same
function runs as plain Python: :data:`COMPILED` says which one runs. ``EGTA_NO_NUMBA=1`` forces the
plain path (to compare the two, or where numba's cache cannot be written).
"""

from __future__ import annotations

import os

try:  # numba is optional; every compiled function must keep working without it
    if os.environ.get("EGTA_NO_NUMBA", "").strip() in ("1", "true", "yes"):
        raise ImportError("disabled by EGTA_NO_NUMBA")
    from numba import njit

    COMPILED = True
except ImportError:  # pragma: no cover - exercised only without numba
    COMPILED = False

    def njit(*args, **kwargs):  # type: ignore[no-redef]
        """The identity decorator (with or without arguments), standing in for numba's."""
        if len(args) == 1 and callable(args[0]) and not kwargs:
            return args[0]

        def wrap(function):
            return function

        return wrap


__all__ = ["COMPILED", "njit"]
