"""analyze_grasp / GraspReport: the data behind ``contactmech grasp --json``."""

from __future__ import annotations

import numpy as np
import pytest

from contactmech import Contact, Grasp, InputError, analyze_grasp

ISSUE_KEYS = {
    "name",
    "dimension",
    "num_contacts",
    "rank_G",
    "rank_Gn",
    "form_closure",
    "force_closure",
    "force_closure_exact",
    "antipodal",
}


def test_pinch_report_matches_the_issue():
    """tests/data/grasps/pinch.yaml (notes Fig. 2.12; pinch, mu = 0.5). rank(G_n) is 1 by hand: both
    normal wrenches are (+-1, 0, 0) (2 would be impossible for any pinch)."""
    g = Grasp([Contact([-1, 0], [1, 0], mu=0.5), Contact([1, 0], [-1, 0], mu=0.5)], name="pinch")
    d = analyze_grasp(g).to_dict()
    assert ISSUE_KEYS <= set(d)
    assert d["name"] == "pinch" and d["dimension"] == 2 and d["num_contacts"] == 2
    assert d["rank_G"] == 3 and d["rank_Gn"] == 1
    assert d["form_closure"]["closed"] is False and d["form_closure"]["d_star"] == 0.0
    assert d["force_closure"]["closed"] is True
    assert d["force_closure"]["d_star"] == pytest.approx(0.5, abs=1e-9)
    assert d["force_closure"]["method"] == "lp"
    assert d["force_closure_exact"]["closed"] is True
    assert d["force_closure_exact"]["method"] == "socp"
    assert d["antipodal"] is True


def test_antipodal_is_none_unless_two_contacts():
    three = Grasp(
        [Contact([np.cos(a), np.sin(a)], [-np.cos(a), -np.sin(a)], mu=0.2) for a in (0, 2, 4)]
    )
    assert analyze_grasp(three).antipodal is None
    one = Grasp([Contact([0, 0], [1, 0], mu=0.2)])
    r = analyze_grasp(one)
    assert r.antipodal is None and r.rank_G == 2 and not r.force_closure.closed


def test_sphere_hard_antipodal_report():
    """Antipodal (the chord is on both normals) yet not force closure: rank(G) = 5."""
    g = Grasp([Contact([-1, 0, 0], [1, 0, 0], mu=0.5), Contact([1, 0, 0], [-1, 0, 0], mu=0.5)])
    r = analyze_grasp(g)
    assert r.antipodal is True and r.rank_G == 5
    assert not r.force_closure.closed and not r.force_closure_exact.closed
    assert r.to_dict()["force_closure"]["d_star"] == 0.0
    assert r.to_dict()["force_closure"]["method"] == "rank"


def test_two_contacts_at_one_point_is_a_valid_grasp():
    """Two fingers at one corner (as in Modern Robotics Ex. 12.7, which has two contacts at
    each of two points) is a grasp to analyse, not an input error: it is simply not
    antipodal (a zero-length segment lies in no cone) and not force closure (rank 2)."""
    g = Grasp([Contact([1, 1], [-1, 0], mu=0.5), Contact([1, 1], [0, -1], mu=0.5)], name="corner")
    try:
        r = analyze_grasp(g)
    except InputError as exc:  # what happens now
        pytest.fail(f"raised {exc}")
    assert r.antipodal is False
    assert not r.force_closure.closed and r.force_closure.rank == 2
