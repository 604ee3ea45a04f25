"""LP3 from fingers (notes §2.2.3; ``fingers`` in grasp files), against hand-derived numbers.

The pinch: contacts at ``(-1, 0)`` (normal ``(1, 0)``, tangent ``(0, 1)``) and ``(1, 0)``
(normal ``(-1, 0)``, tangent ``(0, -1)``), ``mu = 0.5``; world forces ``(f_n1, f_t1)`` and
``(-f_n2, -f_t2)``. LP3 (notes §2.2.3): ``max d  s.t.  G f = 0, J_f f = 0, f_n >= d,
f_n1 + f_n2 <= 2``.

* Two one-joint rods from ``(-+2, 0)`` along the squeeze line (angles ``0`` and ``pi``):
  ``dp/dtheta = (0, 1)`` and ``(0, -1)``, so ``tau_1 = f_t1``, ``tau_2 = f_t2``;
  ``J_f f = 0`` leaves ``f_t = 0`` and ``G f = 0`` gives ``f_n1 = f_n2``: ``d* = 1`` > 0,
  a structural internal force (not closed).
* Two two-link fingers (unit links) from ``(-2, -1)`` at ``(pi/2, -pi/2)`` and from
  ``(2, -1)`` at ``(pi/2, pi/2)``: ``dp/dtheta = [[-1, 0], [1, 1]]`` and
  ``[[-1, 0], [-1, -1]]``; ``tau = (dp/dtheta)^T f_w``. ``J_f f = 0`` forces ``f = 0``:
  ``d* = 0``, closed. LP2's squeeze ``f_n = 1, f_t = 0`` (``d* = 0.5``, the unique
  optimum: four generators of weight ``<= 2 / 4``) loads the joints with
  ``tau_1 = (-1, 0)`` and ``tau_2 = (1, 0)``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from contactmech import Contact, Grasp
from contactmech.errors import InputError
from contactmech.grasp.fingers import GraspFinger, check_fingers, finger_closure
from contactmech.kinematics import PlanarFinger

PINCH = Grasp([Contact([-1, 0], [1, 0], mu=0.5), Contact([1, 0], [-1, 0], mu=0.5)])
RODS = [
    GraspFinger(PlanarFinger([1.0], base=[-2, 0]), [0.0], 0, "left"),
    GraspFinger(PlanarFinger([1.0], base=[2, 0]), [math.pi], 1, "right"),
]
TWO_LINK = [
    GraspFinger(PlanarFinger([1.0, 1.0], base=[-2, -1]), [math.pi / 2, -math.pi / 2], 0),
    GraspFinger(PlanarFinger([1.0, 1.0], base=[2, -1]), [math.pi / 2, math.pi / 2], 1),
]


def test_rods_on_the_squeeze_line_leave_a_structural_force():
    r = finger_closure(PINCH, RODS)
    assert r.closure.closed is False
    assert r.closure.status.value == "structural_internal_force"
    assert r.closure.lp3_d_star == pytest.approx(1.0, abs=1e-9)
    # the structural force needs no torque: tau = 0 by construction
    assert [t.tolist() for t in r.joint_torques] == [[0.0], [0.0]]
    assert np.allclose(r.tips, [[-1, 0], [1, 0]], atol=1e-15)


def test_two_link_fingers_control_the_squeeze():
    r = finger_closure(PINCH, TWO_LINK)
    assert r.closure.closed is True and r.closure.lp3_d_star == pytest.approx(0.0, abs=1e-9)
    assert r.closure.d_star == pytest.approx(0.5, abs=1e-9)
    assert np.allclose(r.joint_torques[0], [-1.0, 0.0], atol=1e-9)
    assert np.allclose(r.joint_torques[1], [1.0, 0.0], atol=1e-9)
    d = r.to_dict()
    assert d["closed"] is True and d["fingers"][1]["contact"] == 1


def test_a_contact_no_finger_touches_is_a_fixed_support():
    """One two-link finger and a palm at contact 1: the finger's torques forbid any force at
    contact 0 (tau = (-f_n1 + f_t1, f_t1) = 0), so no internal force is left: closed."""
    r = finger_closure(PINCH, TWO_LINK[:1])
    assert r.closure.closed and r.closure.lp3_d_star == pytest.approx(0.0, abs=1e-9)
    # one rod and a palm: the rod's torque is f_t1 only, so the squeeze is structural
    r = finger_closure(PINCH, RODS[:1])
    assert not r.closure.closed and r.closure.lp3_d_star == pytest.approx(1.0, abs=1e-9)


def test_no_force_closure_means_no_lp3():
    ice = Grasp([Contact([-1, 0], [1, 0], mu=0.0), Contact([1, 0], [-1, 0], mu=0.0)])
    r = finger_closure(ice, RODS)
    assert r.closure.closed is False and r.closure.lp3_d_star is None


def test_fingertip_checks():
    bent = GraspFinger(PlanarFinger([1.0], base=[-2, 0]), [0.01], 0)
    with pytest.raises(
        InputError, match=r"fingertip at \(-1.00005, 0.00999983\), 0.01 from contact 0"
    ):
        check_fingers(PINCH, [bent])
    near = GraspFinger(PlanarFinger([1.0], base=[-2, 0]), [5e-5], 0)  # 5e-5 < 1e-4 * 1
    check_fingers(PINCH, [near])
    with pytest.raises(InputError, match="non-empty"):
        finger_closure(PINCH, [])
    with pytest.raises(InputError, match="angles"):
        GraspFinger(PlanarFinger([1.0, 1.0]), [0.0], 0)
