"""Start-up time of the ``egta`` command: median wall time of ``egta --version``, ``egta solvers``, ...

Runs each command ``--repeats`` times from a temporary folder (so nothing in the repository is on
the path), with bytecode written (``PYTHONDONTWRITEBYTECODE`` unset: a user's normal setting), and
prints the median and the fastest run, beside ``python -c "import numpy"`` with the same interpreter
(the floor any NumPy program pays) and each command's ratio to it. The last command, ``egta solve
paper.csv``, is the default suite on the paper's 8x8 game: the folder gets the paper's role-sequence
game first (``egta game collaborative-transport``, not timed). A second table lists what each command
imports: the number of modules and which of the heavy libraries (NumPy, SciPy, pandas, numba,
matplotlib, pluggy). Point ``--egta`` at other installations' scripts to compare them in one run: the
runs of each command alternate between the scripts, so a slow spell of the machine falls on all of them.

Usage::

    python benchmarks/startup.py [--egta PATH] [--repeats 9]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

COMMANDS = (("--version",), ("solvers",), ("domains",), ("plugins",), ("solve", "paper.csv"))
HEAVY = ("numpy", "scipy", "pandas", "numba", "matplotlib", "pluggy")
#: The environment of every timed run: bytecode written, as users run Python.
ENVIRONMENT = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def measure(egta: str, arguments: tuple[str, ...], repeats: int, folder: str) -> list[float]:
    """Wall-clock seconds of ``repeats`` runs of ``egta arguments`` (``egta`` may be a list: a whole command)."""
    command = [egta] if isinstance(egta, str) else list(egta)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run([*command, *arguments], cwd=folder, check=True, capture_output=True, env=ENVIRONMENT)
        times.append(time.perf_counter() - start)
    return times


def interpreter_of(script: str) -> str:
    """The Python a console script runs (its ``#!`` line)."""
    first = Path(script).read_text().splitlines()[0]
    return first[2:].strip() if first.startswith("#!") else sys.executable


def imports_of(python: str, arguments: tuple[str, ...], folder: str) -> tuple[int, list[str]]:
    """How many modules ``python -m egta_core arguments`` imports, and which of :data:`HEAVY`."""
    done = subprocess.run(
        [python, "-X", "importtime", "-m", "egta_core", *arguments],
        cwd=folder,
        capture_output=True,
        text=True,
        env=ENVIRONMENT,
    )
    names = [line.rsplit("|", 1)[1].strip() for line in done.stderr.splitlines() if line.startswith("import time:")]
    names = [n for n in names if n != "package"]
    return len(names), [h for h in HEAVY if h in names]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    default = shutil.which("egta") or str(Path(sys.executable).parent / "egta")
    parser.add_argument("--egta", action="append", help=f"egta script(s) to time (default: {default})")
    parser.add_argument("--repeats", type=int, default=15)
    args = parser.parse_args()
    scripts = args.egta or [default]
    with tempfile.TemporaryDirectory() as folder:
        measure(scripts[0], ("game", "collaborative-transport", "-o", "paper.csv", "--no-cache"), 1, folder)
        python = interpreter_of(scripts[0])
        numpy = measure([python, "-c", "import numpy"], (), 1, folder)  # warm
        numpy = statistics.median(measure([python, "-c", "import numpy"], (), args.repeats, folder))
        print("| script | command | median s | fastest s | / import numpy |")
        print("|---|---|---|---|---|")
        print(f'| {python} | python -c "import numpy" | {numpy:.3f} | | 1.00 |')
        for arguments in COMMANDS:
            times: dict[str, list[float]] = {script: [] for script in scripts}
            for script in scripts:
                measure(script, arguments, 1, folder)  # warm the file-system cache
            for _ in range(args.repeats):
                for script in scripts:
                    times[script] += measure(script, arguments, 1, folder)
            for script in scripts:
                runs = times[script]
                median = statistics.median(runs)
                name = "egta " + " ".join(arguments)
                print(f"| {script} | {name} | {median:.3f} | {min(runs):.3f} | {median / numpy:.2f} |")
        print()
        print("| command | modules imported | heavy libraries among them |")
        print("|---|---:|---|")
        for arguments in COMMANDS:
            count, heavy = imports_of(python, arguments, folder)
            print(f"| egta {' '.join(arguments)} | {count} | {', '.join(heavy) or 'none'} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
