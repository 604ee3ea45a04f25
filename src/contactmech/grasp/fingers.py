"""Planar fingers holding a grasp: check the fingertips, run LP3, report the joint torques.

A :class:`GraspFinger` is a :class:`~contactmech.kinematics.PlanarFinger` (base, link
lengths) at joint angles ``angles`` whose tip touches contact ``contact`` of a planar grasp.
:func:`finger_closure` checks that every tip lies on its contact (within
:data:`FINGERTIP_TOLERANCE` of the finger's reach ``sum l_i``), then runs the force
closure with the fingers' joint-torque maps ``J_f = (dp/dtheta)^T`` (notes §2.1), i.e. LP3
(notes §2.2.3, errata: ``d* > 0`` means an internal force that no joint torque controls):

    max d  s.t.  G f = 0,  J_f f = 0,  f_n >= d,  sum f_n <= N.

A contact that no finger touches is a fixed support (a palm): it has no joints, so it adds
no row to ``J_f f = 0``. The joint torques reported are ``tau = J_f f_w`` of the internal
force ``f`` that decided (``f_w`` its world-frame force at each tip, the force the finger
applies to the object): LP2's squeeze when LP3 found no structural force, LP3's structural
force otherwise (whose torques are zero by construction).

>>> import math
>>> from contactmech import Contact, Grasp
>>> pinch = Grasp([Contact([-1, 0], [1, 0], mu=0.5), Contact([1, 0], [-1, 0], mu=0.5)])
>>> rods = [GraspFinger(PlanarFinger([1.0], base=[-2, 0]), [0.0], 0),
...         GraspFinger(PlanarFinger([1.0], base=[2, 0]), [math.pi], 1)]
>>> r = finger_closure(pinch, rods)
>>> r.closure.closed, r.closure.status.value, round(r.closure.lp3_d_star, 9)
(False, 'structural_internal_force', 1.0)
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.grasp.closure import ClosureResult, force_closure
from contactmech.grasp.model import Grasp
from contactmech.kinematics import PlanarFinger
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances
from contactmech.validation import vector

__all__ = [
    "FINGERTIP_TOLERANCE",
    "FingerClosure",
    "GraspFinger",
    "check_fingers",
    "finger_closure",
]

#: A fingertip touches its contact when ``|tip - point| <= FINGERTIP_TOLERANCE * sum l_i``.
FINGERTIP_TOLERANCE = 1e-4


@dataclass(frozen=True, eq=False)
class GraspFinger:
    """A finger at joint angles ``angles`` ``(n,)`` (radians, each relative to the previous
    link) whose tip touches contact index ``contact``; ``name`` for reports."""

    finger: PlanarFinger
    angles: Any
    contact: int
    name: str = ""

    def __post_init__(self) -> None:
        angles = vector(self.angles, "angles", self.finger.num_joints, self.name).copy()
        angles.setflags(write=False)
        object.__setattr__(self, "angles", angles)
        if isinstance(self.contact, bool) or not isinstance(self.contact, (int, np.integer)):
            raise InputError("contact", self.contact, "must be a contact index", self.name)
        object.__setattr__(self, "contact", int(self.contact))

    @property
    def tip(self) -> np.ndarray:
        """Fingertip position ``(2,)``."""
        return self.finger.tip(self.angles)

    @property
    def reach(self) -> float:
        """``sum l_i``: the finger's length scale."""
        return float(self.finger.lengths.sum())


@dataclass(frozen=True, eq=False)
class FingerClosure:
    """LP3 of a grasp held by fingers: the closure result (``lp3_d_star`` set when LP2
    closed), the fingers, their tips ``(F, 2)`` and the joint torques ``tau_i`` ``(n_i,)``
    of the deciding internal force (zeros when no internal force was found)."""

    closure: ClosureResult
    fingers: tuple[GraspFinger, ...]
    tips: np.ndarray
    joint_torques: tuple[np.ndarray, ...]

    def to_dict(self) -> dict[str, Any]:
        """The ``fingers`` block of ``contactmech grasp --json``."""
        r = self.closure
        return {
            "closed": r.closed,
            "lp3_d_star": r.lp3_d_star,
            "status": r.status.value,
            "method": r.method.value,
            "message": r.message,
            "fingers": [
                {
                    "name": f.name,
                    "contact": f.contact,
                    "tip": _clean(tip, f.reach).tolist(),
                    "joint_torques": (tau + 0.0).tolist(),
                }
                for f, tip, tau in zip(self.fingers, self.tips, self.joint_torques)
            ],
        }


def _clean(values: np.ndarray, scale: float) -> np.ndarray:
    """``values`` with rounding noise below ``1e-12 scale`` (and negative zeros) set to 0."""
    return np.where(np.abs(values) > 1e-12 * scale, values, 0.0) + 0.0


def check_fingers(grasp: Grasp, fingers: Sequence[GraspFinger], where: str = "") -> None:
    """:class:`InputError` (naming the finger) for a spatial grasp, a contact index out of
    range or touched twice, or a fingertip farther than the tolerance from its contact."""
    where = where or f"grasp '{grasp.name}'"
    if grasp.dim != 2:
        raise InputError("fingers", len(fingers), "are planar: the grasp must be planar", where)
    seen: dict[int, int] = {}
    for k, f in enumerate(fingers):
        at = f"{where}, finger {f.name or k}"
        if not 0 <= f.contact < grasp.num_contacts:
            raise InputError(
                "contact", f.contact, f"must be a contact index 0..{grasp.num_contacts - 1}", at
            )
        if f.contact in seen:
            raise InputError(
                "contact", f.contact, f"is touched by finger {seen[f.contact]} already", at
            )
        seen[f.contact] = k
        point = grasp.contacts[f.contact].point
        gap = float(np.linalg.norm(f.tip - point))
        if gap > FINGERTIP_TOLERANCE * f.reach:
            tip = ", ".join(f"{x:.6g}" for x in f.tip)
            raise InputError(
                "angles",
                f.angles.tolist(),
                f"put the fingertip at ({tip}), {gap:.3g} from contact {f.contact} "
                f"(tolerance {FINGERTIP_TOLERANCE * f.reach:.3g})",
                at,
            )


def finger_closure(
    grasp: Grasp,
    fingers: Sequence[GraspFinger],
    where: str = "",
    tolerances: Tolerances = DEFAULT_TOLERANCES,
) -> FingerClosure:
    """Check the fingertips and run LP3 (see the module docstring).

    Raises :class:`InputError` (naming the finger) for a spatial grasp, a contact index out
    of range or touched twice, or a fingertip off its contact.
    """
    fingers = tuple(fingers)
    if not fingers:
        raise InputError("fingers", [], "must be a non-empty list", where)
    check_fingers(grasp, fingers, where)
    maps = [np.zeros((0, 2)) for _ in grasp.contacts]
    for f in fingers:
        maps[f.contact] = f.finger.torque_map(f.angles)
    result = force_closure(grasp, finger_jacobians=maps, tolerances=tolerances)
    starts = np.cumsum([0] + [c.num_components for c in grasp.contacts])
    torques = []
    for f in fingers:
        c = grasp.contacts[f.contact]
        if result.forces is None:
            world = np.zeros(2)
        else:
            block = result.forces[starts[f.contact] : starts[f.contact + 1]]
            world = c.jacobian(c.point)[:2] @ block
        tau = maps[f.contact] @ world
        torques.append(_clean(tau, max(1.0, f.reach)))
    return FingerClosure(result, fingers, np.array([f.tip for f in fingers]), tuple(torques))
