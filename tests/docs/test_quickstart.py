"""The quick start's Python code runs as written (issue 5 extends this to every page)."""

import re
from pathlib import Path

DOCS = Path(__file__).resolve().parents[2] / "docs"


def python_blocks(page: str) -> list[str]:
    return re.findall(r"```python\n(.*?)```", (DOCS / page).read_text(), flags=re.S)


def test_quickstart_python_block_runs_and_its_comments_hold():
    (block,) = python_blocks("quickstart.md")
    namespace: dict = {}
    exec(compile(block, "docs/quickstart.md", "exec"), namespace)
    game = namespace["game"]
    assert game.pure_equilibria() == [(1, 1)]  # as the page's comment says
    assert game.regret([[0.5, 0.5], [0.5, 0.5]]) == 0.5
    assert namespace["result"].equilibria[0].regret <= 1e-6
