"""The one timing rule every benchmark uses: the median wall time of ``repeats`` calls."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable


def median_time(call: Callable[[], object], repeats: int) -> float:
    """Median seconds of ``repeats`` calls of ``call`` (no warm-up: callers warm up themselves)."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return statistics.median(times)
