"""Start-up time of the ``egta`` command: median wall time of ``egta --version`` and ``egta solvers``.

Runs each command ``--repeats`` times from an empty temporary folder (so nothing in the
repository is on the path) and prints the median and the fastest run. Point ``--egta``
at another installation's script to compare two installs in one run.

Usage::

    python benchmarks/startup.py [--egta PATH] [--repeats 15]
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

COMMANDS = (("--version",), ("solvers",), ("domains",), ("plugins",))


def measure(egta: str, arguments: tuple[str, ...], repeats: int, folder: str) -> list[float]:
    """Wall-clock seconds of ``repeats`` runs of ``egta arguments``."""
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run([egta, *arguments], cwd=folder, check=True, capture_output=True)
        times.append(time.perf_counter() - start)
    return times


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    default = shutil.which("egta") or str(Path(sys.executable).parent / "egta")
    parser.add_argument("--egta", action="append", help=f"egta script(s) to time (default: {default})")
    parser.add_argument("--repeats", type=int, default=15)
    args = parser.parse_args()
    scripts = args.egta or [default]
    with tempfile.TemporaryDirectory() as folder:
        print("| script | command | median s | fastest s |")
        print("|---|---|---|---|")
        for script in scripts:
            for arguments in COMMANDS:
                measure(script, arguments, 1, folder)  # warm the file-system cache
                times = measure(script, arguments, args.repeats, folder)
                print(f"| {script} | egta {' '.join(arguments)} | {statistics.median(times):.3f} | {min(times):.3f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
