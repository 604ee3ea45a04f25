"""The demo's synthesis section shows the robust epsilon of its best grasps."""

from __future__ import annotations


def test_demo_reports_robust_epsilon_of_the_best_grasps(demo_run):
    numbers = demo_run.summary["report"]["synthesis"]
    robust = numbers["robust"]
    assert len(robust) == len(numbers["plans"]) == 2
    for r, plan in zip(robust, numbers["plans"]):
        assert r["samples"] == 200 and r["status"] == "solved"
        # the best nominal grasp of a plan is scored again as the nominal of its samples
        assert abs(r["nominal"] - plan["grasps"][0]["quality"]["ferrari_canny"]) < 1e-9
        assert 0.0 <= r["quantile"] <= r["mean"] <= r["nominal"]
