"""Every kind of report, opened from disk in headless Chromium: no console error, no request, every
section and image there and non-empty; a screenshot of each is saved beside the page.

Needs Debian's ``chromium`` and the ``playwright`` package (the ``test`` extra; ``.ci/run`` installs
Chromium when it is missing). Elsewhere the tests skip — unless ``EGTA_BROWSER_TESTS=required`` (set
by ``.ci/run``), which makes a missing browser a failure.
"""

import os
import shutil
from pathlib import Path

import pytest

from egta_core.reporting import write_report

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
#: The flags a closed network needs (no background connections, no component updates).
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture(scope="module")
def browser():
    required = os.environ.get("EGTA_BROWSER_TESTS") == "required"
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        if required:
            pytest.fail("playwright is not installed (pip install '.[test]')")
        pytest.skip("playwright is not installed (pip install '.[test]')")
    if CHROMIUM is None:
        if required:
            pytest.fail("chromium is not installed (apt-get install chromium)")
        pytest.skip("chromium is not installed (apt-get install chromium)")
    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        yield launched
        launched.close()


def open_report(browser, page_file: Path) -> dict:
    page = browser.new_page(viewport={"width": 1200, "height": 900})
    errors: list[str] = []
    requests: list[str] = []
    page.on("console", lambda message: errors.append(message.text) if message.type == "error" else None)
    page.on("pageerror", lambda error: errors.append(str(error)))
    page.on("request", lambda request: requests.append(request.url))
    page.goto(page_file.resolve().as_uri())
    page.wait_for_load_state("load")
    found = page.evaluate(
        """() => ({
            sections: Array.from(document.querySelectorAll("section")).map(s => ({
                name: s.dataset.section, text: s.innerText.trim().length,
                empty: Array.from(s.querySelectorAll("img")).filter(i => !(i.complete && i.naturalWidth > 0)).length
                     + Array.from(s.querySelectorAll("svg")).filter(v => v.getBoundingClientRect().width < 10).length,
                figures: s.querySelectorAll("img, svg").length})),
        })"""
    )
    screenshot = page_file.with_suffix(".png")
    page.screenshot(path=str(screenshot), full_page=True)
    page.close()
    foreign = [url for url in requests if url != page_file.resolve().as_uri() and not url.startswith("data:")]
    return {"errors": errors, "requests": foreign, "screenshot": screenshot, **found}


def check(result: dict, sections: list[str], figures: dict[str, int]) -> None:
    shown = {s["name"]: s for s in result["sections"]}
    missing = [name for name in sections if name not in shown]
    assert not missing, f"sections missing from the page: {missing} (it has {list(shown)})"
    assert not result["errors"], f"console errors: {result['errors']}"
    assert not result["requests"], f"the page asked for: {result['requests']}"
    for name in sections:
        assert shown[name]["text"] > 0, f"section {name!r} is empty"
        assert shown[name]["empty"] == 0, f"section {name!r} has {shown[name]['empty']} empty image(s) or figure(s)"
    for name, at_least in figures.items():
        assert shown[name]["figures"] >= at_least, (
            f"section {name!r}: {shown[name]['figures']} figures, want {at_least}"
        )
    assert result["screenshot"].stat().st_size > 10_000


def test_a_game_report_loads_clean_in_chromium(browser, game_file, tmp_path):
    result = open_report(browser, write_report(game_file, tmp_path / "game.html"))
    check(result, ["The game", "Costs", "Equilibria", "Response graph"], {"Costs": 2, "Response graph": 1})


def test_a_study_report_loads_clean_in_chromium(browser, study_folder, tmp_path):
    result = open_report(browser, write_report(study_folder, tmp_path / "study.html"))
    check(result, ["Run", "Claims", "Figures", "Episodes"], {"Claims": 1, "Figures": 1, "Episodes": 1})


def test_an_exploration_report_loads_clean_in_chromium(browser, exploration_folder, tmp_path):
    result = open_report(browser, write_report(exploration_folder, tmp_path / "explore.html"))
    check(result, ["Result", "Gain", "Populations", "Equilibrium"], {"Gain": 2, "Populations": 1})
