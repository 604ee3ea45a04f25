"""A task-space DMP as the free-direction reference of hybrid position–force control (a
DMP drives an arm "to wipe along a surface with constant normal force").

The ``dmp_hybrid`` scene type is :class:`~contactmech.control.arm.hybrid.HybridControl` whose
reference is :func:`~contactmech.control.arm.dmp_impedance.dmp_reference`'s rollout: along the
position-controlled task axes (``selection`` 1, the surface's tangent) the end effector
follows the DMP, ``F~_pos = K (x~_d - x~) + D (x~_d_dot - x~_dot) + u~_Ip``; along the
force-controlled axes (the surface normal) the PI force servo holds the applied force at
``f~_d`` whatever the stroke does, ``F~_force = f~_d + k_p e~ + u~_I - D x~_dot``. The DMP's
components along the force axes are ignored (Raibert & Craig 1981: the selection matrix
removes them).

**Approach.** Before contact the force error is ``e~ = f~_d`` (nothing is measured): the
command ``(1 + k_p) f~_d + u~_I`` accelerates the end effector towards the surface and the
damping ``D`` bounds the speed (terminal speed ``|F~_force| / D``), so the hybrid law makes its
own approach; start the DMP's ``start_time`` after contact has settled.

Compared with ``dmp_impedance`` (the normal force ``k_n d`` of a reference a depth ``d`` below
the surface, disturbed by the arm's inertia coupling during the stroke's accelerations), the
normal force is measured and servoed: the example ``scene_dmp_wipe.yaml`` holds 5 N within a
few per cent over the whole stroke against Coulomb friction ``mu = 0.3``.

>>> from contactmech.control.arm.base import controller_from_dict
>>> from contactmech.dynamics.arm import Link, PlanarArm
>>> arm = PlanarArm("two", links=(Link(1.0, 1.0), Link(1.0, 1.0)), q0=[0.0, np.pi / 2])
>>> t = np.linspace(0.0, 1.0, 21)
>>> entry = {"type": "dmp_hybrid", "selection": [1, 0], "force": [0.0, -5.0],
...          "demonstration": np.column_stack([t, 0.2 * t, 0 * t]).tolist(),
...          "start": [1.0, 0.0], "goal": [1.4, 0.0], "tau": 1.0, "n_basis": 5}
>>> ctl = controller_from_dict(entry, arm, np.zeros(2))
>>> type(ctl).__name__, ctl.reference.at(0.0)[0].round(6).tolist()
('HybridControl', [1.0, 0.0])
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from contactmech.control.arm.base import register_controller
from contactmech.control.arm.dmp_impedance import DMP_KEYS, dmp_reference_from
from contactmech.control.arm.hybrid import HYBRID_KEYS, HybridControl, hybrid_options
from contactmech.dynamics.arm import PlanarArm
from contactmech.schema import check_keys

__all__: list[str] = []


def _from_dict(
    data: Mapping[str, Any], arm: PlanarArm, gravity: np.ndarray, where: str
) -> HybridControl:
    required = ("selection", "force", "demonstration", "start", "goal", "tau")
    check_keys(data, ("type", *DMP_KEYS, *HYBRID_KEYS), where, required=required)
    return HybridControl(
        arm, gravity, reference=dmp_reference_from(data, where), **hybrid_options(data, where)
    )


register_controller("dmp_hybrid", _from_dict)
