"""Run a markdown page's code as a reader would, so the docs cannot go stale.

Blocks, in page order, in one temporary folder per page:

- a block right after ``<!-- file: PATH -->`` is written to ``PATH`` (relative to the
  folder) — or, with ``<!-- file: PATH same-as: REPO_PATH -->``, must also equal the
  repository file ``REPO_PATH`` (the tutorial's files are the example package's files);
- ``python`` blocks run in one namespace per page;
- ``console`` blocks: each ``$ command`` runs in bash; the lines after it, up to the next
  ``$``, must be its standard output (``...`` on a line of its own matches any lines);
- ``bash`` blocks: each command must succeed (``pip install`` and ``python3.11 -m venv``
  lines are skipped: the test environment is the install);
- ``text``, ``json``, ``toml`` and unlabelled blocks are shown, not run.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FENCE = re.compile(
    r"(?:<!-- file: (?P<file>\S+)(?: same-as: (?P<same>\S+))? -->\n)?```(?P<lang>[\w-]*)\n(?P<body>.*?)```", re.S
)
SKIP = ("pip install", "python3.11 -m venv", "source ")


def blocks(page: Path) -> list[dict]:
    """Every fenced block of ``page`` with its language and file marker."""
    return [m.groupdict() for m in FENCE.finditer(page.read_text())]


def _environment() -> dict:
    env = dict(os.environ)
    env["PATH"] = str(Path(sys.executable).parent) + os.pathsep + env.get("PATH", "")
    env["MPLBACKEND"] = "Agg"
    env.setdefault("EGTA_CACHE_DIR", str(Path(env.get("TMPDIR", "/tmp")) / "egtakit-docs-cache"))
    return env


def _commands(body: str) -> list[str]:
    joined = body.replace("\\\n", " ")
    return [line.strip() for line in joined.splitlines() if line.strip() and not line.strip().startswith("#")]


def _matches(expected: list[str], actual: list[str]) -> bool:
    if not expected:
        return True
    if expected[0] == "...":
        rest = expected[1:]
        return any(_matches(rest, actual[i:]) for i in range(len(actual) + 1))
    return bool(actual) and _line_matches(expected[0], actual[0]) and _matches(expected[1:], actual[1:])


def _line_matches(expected: str, actual: str) -> bool:
    """Equal, where ``[..]`` in the expected line stands for any text (timings, say)."""
    pattern = ".*".join(re.escape(part) for part in expected.rstrip().split("[..]"))
    return re.fullmatch(pattern, actual.rstrip()) is not None


def run_page(page: Path, folder: Path) -> None:
    """Run every runnable block of ``page`` in ``folder``; raise AssertionError on a mismatch."""
    env = _environment()
    namespace: dict = {"__name__": "__docs__"}
    old = os.getcwd()
    os.chdir(folder)
    try:
        for number, block in enumerate(blocks(page), start=1):
            where = f"{page.name}, block {number}"
            body, lang = block["body"], block["lang"]
            if block["file"]:
                target = folder / block["file"]
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_text(body)
                if block["same"]:
                    real = (ROOT / block["same"]).read_text()
                    assert body == real, f"{where}: differs from {block['same']} — update the docs or the file"
            elif lang == "python":
                exec(compile(body, where, "exec"), namespace)
            elif lang == "bash":
                for command in _commands(body):
                    if command.startswith(SKIP):
                        continue
                    done = subprocess.run(
                        ["bash", "-c", command], cwd=folder, env=env, capture_output=True, text=True, timeout=600
                    )
                    assert done.returncode == 0, f"{where}: `{command}` failed:\n{done.stderr[-2000:]}"
            elif lang == "console":
                chunks = re.split(r"^\$ ", body, flags=re.M)
                for chunk in chunks[1:]:
                    command, _, output = chunk.partition("\n")
                    done = subprocess.run(
                        ["bash", "-c", command], cwd=folder, env=env, capture_output=True, text=True, timeout=600
                    )
                    assert done.returncode == 0, f"{where}: `{command}` failed:\n{done.stderr[-2000:]}"
                    expected = output.rstrip("\n").splitlines()
                    actual = done.stdout.rstrip("\n").splitlines()
                    assert _matches(expected, actual), (
                        f"{where}: `{command}` printed\n"
                        + "\n".join(actual)
                        + "\n\nbut the page shows\n"
                        + "\n".join(expected)
                    )
    finally:
        os.chdir(old)
