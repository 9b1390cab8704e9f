"""The code base stays ruff clean (configured in pyproject.toml)."""

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_ruff_check_is_clean():
    ruff = shutil.which("ruff") or str(Path(sys.executable).parent / "ruff")
    completed = subprocess.run([ruff, "check", "--no-cache", str(ROOT)], capture_output=True, text=True, cwd=ROOT)
    assert completed.returncode == 0, completed.stdout + completed.stderr


def test_mypy_is_clean_on_the_packages():
    """egta_core, solvers and domains type-check (configured in pyproject.toml: [tool.mypy])."""
    mypy = str(Path(sys.executable).parent / "mypy")
    completed = subprocess.run(
        [mypy, "--cache-dir", "/dev/null", "--no-error-summary"], capture_output=True, text=True, cwd=ROOT
    )
    assert completed.returncode == 0, completed.stdout + completed.stderr
