import math

import pytest

from egtakit_domains.collaborative_transport.findings import gap_closed, sentence, suite_findings, verdict


@pytest.mark.parametrize(
    ("measure", "low", "high", "expected"),
    [
        ("team_objective", -3.0, -0.1, "significantly lower"),
        ("team_objective", 0.2, 4.0, "significantly higher"),
        ("team_cost", -1.0, 1.0, "no significant difference (the interval contains 0)"),
        ("min_human_distance", 0.01, 0.2, "significantly farther"),
        ("min_human_distance", -0.2, -0.01, "significantly closer"),
        ("team_cost", math.nan, math.nan, "no interval (fewer than two scenarios)"),
    ],
)
def test_a_difference_is_significant_only_when_its_interval_excludes_zero(measure, low, high, expected):
    assert verdict(measure, low, high) == expected


def test_a_sentence_carries_the_numbers_it_was_written_from():
    text = sentence("closed-loop", "static L/L", "team_objective", -7.69, -14.69, -0.68, 46, 1, 3, 50, 0.0004)
    assert text == (
        "closed-loop − static L/L, J: -7.7 [-14.7, -0.7]; lower in 46 of 50 scenarios (1 tied, 3 higher, "
        "Wilcoxon p < 0.001): significantly lower."
    )
    far = sentence("x", "y", "min_human_distance", 0.04, -0.001, 0.08, 19, 22, 9, 50)
    assert "+0.04 m [-0.00, 0.08]; farther in 19 of 50 scenarios (22 tied, 9 closer)" in far


def test_findings_follow_the_paired_rows_and_name_the_least_j():
    rows = [
        {"method": m, "reference": "ref", "measure": "team_objective", "difference": d, "difference_low": d - 1,
         "difference_high": d + 1, "wins": 3, "ties": 0, "losses": 1, "scenarios": 4}
        for m, d in (("a", -5.0), ("b", 0.5))
    ]  # fmt: skip
    found = suite_findings(rows, ["a", "b"])
    assert found[0].startswith("a − ref, J: -5.0 [-6.0, -4.0]") and found[0].endswith("significantly lower.")
    assert found[1].endswith("no significant difference (the interval contains 0).")
    assert found[-1] == "Least J of all methods: a (-5.0 against ref)."
    rows[0]["difference_high"] = 0.5  # the statement changes with the numbers
    assert suite_findings(rows, ["a"])[0].endswith("no significant difference (the interval contains 0).")


def test_the_gap_closed_is_a_share_of_the_distance_to_the_optimum():
    assert gap_closed(95.0, 100.0, 90.0) == pytest.approx(0.5)
    assert gap_closed(90.0, 100.0, 90.0) == pytest.approx(1.0)
    assert gap_closed(101.0, 100.0, 90.0) == pytest.approx(-0.1)
    assert gap_closed(95.0, 100.0, 100.0) is None  # the optimum is no better: nothing to close
