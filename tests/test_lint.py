"""The code base stays ruff clean (configured in pyproject.toml)."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_ruff_check_is_clean():
    ruff = shutil.which("ruff") or str(Path(sys.executable).parent / "ruff")
    completed = subprocess.run([ruff, "check", "--no-cache", str(ROOT)], capture_output=True, text=True, cwd=ROOT)
    assert completed.returncode == 0, completed.stdout + completed.stderr


def _mypy_cache() -> Path:
    """A mypy cache outside the checkout, kept between runs (a cold run takes several times a warm one);
    mypy checks each cached module's hash, so a stale entry is re-checked, never trusted."""
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "egtakit" / "mypy"


def test_mypy_is_clean_on_the_packages():
    """egta_core, solvers and domains type-check (configured in pyproject.toml: [tool.mypy])."""
    mypy = str(Path(sys.executable).parent / "mypy")
    completed = subprocess.run(
        [mypy, "--cache-dir", str(_mypy_cache()), "--no-error-summary"], capture_output=True, text=True, cwd=ROOT
    )
    assert completed.returncode == 0, completed.stdout + completed.stderr
