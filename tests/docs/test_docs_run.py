"""Every page in docs/ runs as written (see tests/docs/runner.py), and every hook is documented and tested."""

import re

import pytest

from egta_core.plugins import hookspecs
from tests.docs.runner import ROOT, blocks, run_page

PAGES = sorted((ROOT / "docs").glob("*.md"))
#: Pages whose commands run experiments (seconds to a minute each): scheduled first in parallel runs.
EXPENSIVE = {"collaborative_transport.md", "quickstart.md", "samples.md", "teams.md", "tutorial_domain_plugin.md"}


@pytest.mark.parametrize(
    "page",
    [pytest.param(p, marks=[pytest.mark.expensive] if p.name in EXPENSIVE else [], id=p.name) for p in PAGES],
)
def test_page_runs_as_written(page, tmp_path):
    run_page(page, tmp_path)


def hook_names():
    return sorted(name for name in dir(hookspecs) if name.startswith("egta_") and callable(getattr(hookspecs, name)))


def test_there_are_hooks():
    assert hook_names() == ["egta_register_domains", "egta_register_oracles", "egta_register_solvers"]


@pytest.mark.parametrize("hook", hook_names())
def test_every_hook_has_a_reference_section(hook):
    reference = (ROOT / "docs" / "reference_hooks.md").read_text()
    assert re.search(rf"^## `{hook}\(", reference, flags=re.M), f"docs/reference_hooks.md has no section for {hook}"


@pytest.mark.parametrize("hook", hook_names())
def test_every_hook_has_a_test(hook):
    tests = "".join(p.read_text() for p in (ROOT / "tests").rglob("test_*.py") if p.name != "test_docs_run.py")
    assert f"def {hook}(" in tests, f"no test implements {hook}"


@pytest.mark.parametrize(
    "page",
    [
        "tutorial_domain_plugin.md",
        "howto_solver_plugin.md",
        "howto_compare_solvers.md",
        "howto_pandas.md",
        "quickstart.md",
        "reference_hooks.md",
    ],
)
def test_tutorials_and_how_tos_have_code_that_runs(page):
    assert any(b["lang"] in ("python", "console", "bash") for b in blocks(ROOT / "docs" / page))


def contract_names():
    from egta_core import contracts

    return sorted(
        name
        for name in contracts.__all__
        if isinstance(getattr(contracts, name), type) and getattr(getattr(contracts, name), "_is_protocol", False)
    )


def test_there_are_contracts():
    assert {"Simulator", "Domain", "EpisodeWriter", "Experiment", "ProfileCache"} <= set(contract_names())


@pytest.mark.parametrize("name", contract_names())
def test_every_contract_has_a_reference_section(name):
    reference = (ROOT / "docs" / "reference_hooks.md").read_text()
    assert re.search(rf"^### `{name}`$", reference, flags=re.M), f"docs/reference_hooks.md has no section for {name}"


@pytest.mark.parametrize("name", contract_names())
def test_every_contract_is_named_in_a_test(name):
    tests = "".join(p.read_text() for p in (ROOT / "tests").rglob("test_*.py") if p.name != "test_docs_run.py")
    kit = (ROOT / "egta_core" / "testing.py").read_text()
    assert name in tests or name in kit, f"no test or conformance check uses {name}"


def test_every_link_between_pages_points_at_a_page_that_exists():
    # solvers.md linked to a plugins.md that never existed
    broken = []
    for page in [ROOT / "README.md", *PAGES]:
        for target in re.findall(r"\]\(([^)#\s]+\.md)(?:#[^)]*)?\)", page.read_text(encoding="utf-8")):
            if "://" not in target and not (page.parent / target).is_file():
                broken.append(f"{page.relative_to(ROOT)} -> {target}")
    assert not broken, broken
