"""How long ``egta report`` takes on a default ``egta reproduce`` folder, and how large the page is.

    python benchmarks/report.py FOLDER [--repeats R]

FOLDER: the output of ``egta reproduce --out FOLDER`` (the README's first command). The goal
(issue 30): the page written in at most 10 s and at most 15 MB. Times: median of R repeats, the
report's own work only (the plugin host is loaded once before).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from egta_core.api import default_host
from egta_core.reporting import write_report


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("folder", type=Path)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    host = default_host()
    times = []
    with tempfile.TemporaryDirectory() as scratch:
        out = Path(scratch) / "report.html"
        for _ in range(args.repeats):
            start = time.perf_counter()
            write_report(args.folder, out, host=host)
            times.append(time.perf_counter() - start)
        size = out.stat().st_size
    episodes = len(list(args.folder.glob("*/summary.json")))
    print(
        f"{args.folder}: {episodes} episodes; report {size / 1e6:.2f} MB in {statistics.median(times):.2f} s "
        f"(median of {args.repeats}; goal <= 10 s and <= 15 MB)"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
