"""fishrl.eval.metrics: the suites' targets."""

from __future__ import annotations

import math

import pytest

from fishrl.eval.metrics import targets_met

HELD = {"settled": 36.0, "sse_within_5deg": 36.0, "held_5deg_last": 34.0, "median_swing_deg": 10.0}
PATHS = {"waypoints_fewest": 4.0, "line_worst_final_cte_cm": 2.0}


@pytest.mark.parametrize(
    ("change", "met"),
    [
        ({}, True),
        ({"settled": 35.0}, False),
        ({"sse_within_5deg": 35.0}, False),
        ({"held_5deg_last": 33.0}, False),
        ({"median_swing_deg": 10.1}, False),
        ({"median_swing_deg": math.nan}, False),  # no target settled
    ],
)
def test_the_hold_targets_are_each_a_bound(change, met):
    assert targets_met({**HELD, **change}, 36) is met


def test_the_hold_targets_scale_with_the_grid():
    """34 of 36 is a share: a 72-target grid needs 68 held and every target settled."""
    grid = {**HELD, "settled": 72.0, "sse_within_5deg": 72.0}
    assert targets_met({**grid, "held_5deg_last": 68.0}, 72)
    assert not targets_met({**grid, "held_5deg_last": 67.0}, 72)
    assert not targets_met({**HELD}, 72)


@pytest.mark.parametrize(
    ("change", "met"),
    [({}, True), ({"waypoints_fewest": 3.0}, False), ({"line_worst_final_cte_cm": 2.1}, False)],
)
def test_the_agents_targets_need_the_hold_and_the_paths(change, met):
    assert targets_met({**HELD, **PATHS, **change}, 36) is met
    assert targets_met({**PATHS, **change}, 0) is met
    assert not targets_met({**HELD, "held_5deg_last": 0.0, **PATHS}, 36)


def test_a_summary_with_no_suite_meets_nothing():
    assert not targets_met({"mean_abs_error_deg": 0.0}, 36)


def test_a_validation_summary_says_how_many_targets_its_grid_holds():
    assert targets_met({**HELD, "targets": 36.0}) and not targets_met({**HELD, "targets": 72.0})


def test_the_agent_score_with_hold_swing_counts_the_swing_beside_the_hold():
    """validation.score=hold_swing on an agent summary: the hold part reads the mean of the last
    30 s' error and the median swing, so of two rounds that hold and swim alike the one that swings
    less wins (with the default score it is the other); no target settled scores no hold part."""
    from fishrl.eval.metrics import validation_score

    def agent(last_deg: float, swing_deg: float) -> dict[str, float]:
        return {
            "mean_last_abs_max_deg": last_deg,
            "median_swing_deg": swing_deg,
            "waypoints_visited": 4.0,
            "waypoints_total": 4.0,
            "line_worst_final_cte_cm": 1.0,
        }

    held, swings = agent(3.0, 11.0), agent(3.4, 8.8)
    assert validation_score(held, "hold", 2.0) > validation_score(swings, "hold", 2.0)
    assert validation_score(swings, "hold_swing", 2.0) > validation_score(held, "hold_swing", 2.0)
    assert validation_score(held, "hold_swing", 2.0) == pytest.approx(1.0 - 7.0 / 20.0 + 1.0 + 1.0)
    assert validation_score(agent(3.0, math.nan), "hold_swing", 2.0) == pytest.approx(2.0)
