"""Each kind of report holds its sections and figures, and nothing on it is fetched."""

import re

import numpy as np
import pytest

from egta_core.errors import EgtaError
from egta_core.games.metagame import MetaGame
from egta_core.reporting import report_page
from egta_core.reporting.game import game_report, sink_components
from egta_core.reporting.markdown import to_html
from tests.conftest import run_egta

#: What a page that fetches something would contain.
FETCHES = re.compile(r"<script[^>]+src=|<link[^>]+href=|@import|url\(\s*['\"]?https?:|<img[^>]+src=\"https?:", re.I)


def sections(html):
    return re.findall(r'<section id="[^"]+" data-section="([^"]+)">', html)


def test_a_game_report_shows_size_costs_answers_and_the_response_graph(game_file):
    html = report_page(game_file).html()
    assert sections(html) == ["The game", "Costs", "Equilibria", "Response graph"]
    assert html.count('aria-label="cost of P') == 2  # one heatmap per player
    assert "lemke-howson" in html and "vertex-enumeration" in html
    assert 'aria-label="response graph"' in html and not FETCHES.search(html)


def test_missing_profiles_are_marked_and_the_solvers_say_they_need_them():
    costs = np.arange(8, dtype=float).reshape(2, 2, 2)
    costs[1, 1] = np.nan
    html = game_report(MetaGame(costs), "partial.csv").html()
    assert "1 missing" in html and ": missing</title>" in html
    assert "solvers need every profile" in html and "response graph needs every profile" in html


def test_the_sinks_of_the_response_graph_are_the_pure_equilibria_or_a_cycle():
    coordination = MetaGame(np.array([[[1, 1], [3, 3]], [[3, 3], [2, 2]]], dtype=float))
    html = game_report(coordination, "coordination.csv").html()
    assert (
        '<td class="num">1</td><td>1 / 1</td></tr><tr><td class="num">2</td><td class="num">1</td><td>2 / 2</td>'
        in html
    )
    # rock-paper-scissors: the only sink is the cycle through the six off-diagonal profiles
    assert sink_components(3, [(0, 1), (1, 2), (2, 0)]) == [[0, 1, 2]]
    assert sink_components(3, [(0, 1), (2, 1)]) == [[1]]


def test_a_large_game_gets_a_sentence_instead_of_a_graph():
    big = MetaGame(np.random.default_rng(0).standard_normal((20, 20, 2)))
    html = game_report(big, "big.csv", graph_limit=100).html()
    assert "400 pure profiles is more than the 100 a response graph is drawn for" in html


def test_role_symmetric_and_sampled_games_report_their_kind():
    from egta_core.games.role_symmetric import RoleSymmetricGame

    payoff = np.array([[0, -1, 1], [1, 0, -1], [-1, 1, 0]], dtype=float)
    symmetric = RoleSymmetricGame.from_metagame(MetaGame(np.stack([-payoff, -payoff.T], -1)))
    html = game_report(symmetric, "rps.json").html()
    assert "A role-symmetric game: all (2 players, 3 strategies)" in html and "replicator-dynamics" in html
    rng = np.random.default_rng(1)
    samples = rng.standard_normal((40, 2))
    profiles = np.array([(a, b) for a in range(2) for b in range(2)] * 10)
    sampled = MetaGame.from_samples((2, 2), profiles, samples)
    html = game_report(sampled, "sampled.csv").html()
    assert "sampled: 10–10 samples a profile" in html and "regret 95% CI" in html and "certified ≤" in html


def test_a_study_report_shows_the_run_its_pages_figures_and_episodes(study_folder):
    html = report_page(study_folder).html()
    assert sections(html) == ["Run", "Claims", "Figures", "Episodes"]
    assert "92.1 s" in html and "collaborative-transport" in html
    assert '<table class="sortable"><thead><tr><th>method</th>' in html and "<strong>paired</strong>" in html
    assert html.count("data:image/png;base64,") == 3  # table1.png in the claims and in the figures, one trajectory
    assert "<summary>closed-loop</summary>" in html and not FETCHES.search(html)


def test_an_exploration_report_shows_the_stop_the_gain_and_the_populations(exploration_folder):
    html = report_page(exploration_folder).html()
    assert sections(html) == ["Result", "Gain", "Populations", "Equilibrium"]
    assert "a certificate: the answer is an ε-equilibrium of the whole game" in html
    assert html.count('aria-label="largest gain (cost units) against') == 2


def test_a_folder_that_is_neither_is_refused_in_one_line(tmp_path):
    with pytest.raises(EgtaError, match="neither an egta reproduce run"):
        report_page(tmp_path)
    with pytest.raises(EgtaError, match="no such file or folder"):
        report_page(tmp_path / "nope.csv")


def test_markdown_tables_lists_code_and_links():
    html = to_html("## Head\n\nSee [the docs](https://example.org) and [a file](suite.csv).\n\n```\nx < 1\n```\n")
    assert "<h4>Head</h4>" in html and '<a href="https://example.org">the docs</a>' in html
    assert "a file" in html and 'href="suite.csv"' not in html and "<pre><code>x &lt; 1</code></pre>" in html


def test_egta_report_writes_the_page_and_says_where(tmp_path, game_file):
    done = run_egta("report", str(game_file), "-o", str(tmp_path / "out" / "game.html"))
    assert done.stdout.startswith(f"wrote {tmp_path / 'out' / 'game.html'} (") and "open it in a browser" in done.stdout
    assert (tmp_path / "out" / "game.html").read_text().startswith("<!DOCTYPE html>")
