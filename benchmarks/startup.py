"""Start-up time of the ``egta`` command: median wall time of ``egta --version``, ``egta solvers``, ...

Runs each command ``--repeats`` times from a temporary folder (so nothing in the repository is on
the path) and prints the median and the fastest run. The last command, ``egta solve paper.csv``, is
issue 13's "the default suite on the paper's 8x8 game": the folder gets the paper's role-sequence
game first (``egta game collaborative-transport``, not timed). Point ``--egta`` at other
installations' scripts to compare them in one run: the runs of each command alternate between the
scripts, so a slow spell of the machine falls on all of them.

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

COMMANDS = (("--version",), ("solvers",), ("domains",), ("plugins",), ("solve", "paper.csv"))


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
        measure(scripts[0], ("game", "collaborative-transport", "-o", "paper.csv", "--no-cache"), 1, folder)
        print("| script | command | median s | fastest s |")
        print("|---|---|---|---|")
        for arguments in COMMANDS:
            times: dict[str, list[float]] = {script: [] for script in scripts}
            for script in scripts:
                measure(script, arguments, 1, folder)  # warm the file-system cache
            for _ in range(args.repeats):
                for script in scripts:
                    times[script] += measure(script, arguments, 1, folder)
            for script in scripts:
                runs = times[script]
                print(f"| {script} | egta {' '.join(arguments)} | {statistics.median(runs):.3f} | {min(runs):.3f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
