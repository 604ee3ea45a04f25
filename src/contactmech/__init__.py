"""contactmech: the mechanics of robotic manipulation.

Contact frames and Jacobians, friction cones, grasp analysis (form and force closure,
antipodal grasps), quasi-static planar pushing and rigid-body contact dynamics with Coulomb
friction. See the README for the conventions (frames, signs, units, array shapes).

>>> import contactmech as cm
>>> pinch = cm.Grasp([cm.Contact([-1, 0], [1, 0], mu=0.5), cm.Contact([1, 0], [-1, 0], mu=0.5)])
>>> cm.force_closure(pinch).closed, cm.form_closure(pinch).closed
(True, False)
>>> cm.lcp.solve([[2.0, 1.0], [1.0, 2.0]], [-1.0, -1.0]).z.round(6)
array([0.333333, 0.333333])
"""

from __future__ import annotations

from contactmech import lcp
from contactmech.contact import Contact, ContactModel
from contactmech.dynamics.settings import StepSettings
from contactmech.dynamics.simulate import OverlapWarning, Scene, Trajectory, simulate
from contactmech.dynamics.sweep_run import simulate_many
from contactmech.errors import ContactMechError, FileFormatError, InputError
from contactmech.files.grasp_file import load_grasps
from contactmech.files.push_file import PushProblem, load_push
from contactmech.files.scene_file import load_scene
from contactmech.friction import cone_facets, cone_generators, in_cone, wrench_cone
from contactmech.grasp import (
    BATCH_METHODS,
    BATCH_STATUSES,
    BatchClosureResult,
    BatchQualityResult,
    ClosureResult,
    ClosureStatus,
    FerrariCannyResult,
    Grasp,
    GraspQuality,
    QualityStatus,
    ferrari_canny,
    ferrari_canny_batch,
    ferrari_canny_from_wrenches,
    force_closure,
    force_closure_batch,
    form_closure,
    form_closure_batch,
    grasp_matrix,
    grasp_quality,
    is_antipodal,
    isotropy,
    min_singular_value,
    normal_grasp_matrix,
    wrench_ellipsoid_volume,
)
from contactmech.grasp.report import GraspReport, analyze_grasp
from contactmech.kinematics import PlanarFinger, hand_jacobian, joint_torques
from contactmech.lcp import LCPResult, LCPStatus
from contactmech.pushing import (
    LimitSurface,
    PushReport,
    PushSetup,
    analyze_push,
    limit_surface,
    motion_cone,
    push_twist,
    simulate_push,
    stable_pushing,
)
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances

__version__ = "0.1.0"

__all__ = [
    "BATCH_METHODS",
    "BATCH_STATUSES",
    "DEFAULT_TOLERANCES",
    "BatchClosureResult",
    "BatchQualityResult",
    "ClosureResult",
    "ClosureStatus",
    "Contact",
    "ContactMechError",
    "ContactModel",
    "FerrariCannyResult",
    "FileFormatError",
    "Grasp",
    "GraspQuality",
    "GraspReport",
    "InputError",
    "LCPResult",
    "LCPStatus",
    "LimitSurface",
    "OverlapWarning",
    "PlanarFinger",
    "PushProblem",
    "PushReport",
    "PushSetup",
    "QualityStatus",
    "Scene",
    "StepSettings",
    "Tolerances",
    "Trajectory",
    "__version__",
    "analyze_grasp",
    "analyze_push",
    "cone_facets",
    "cone_generators",
    "ferrari_canny",
    "ferrari_canny_batch",
    "ferrari_canny_from_wrenches",
    "force_closure",
    "force_closure_batch",
    "form_closure",
    "form_closure_batch",
    "grasp_matrix",
    "grasp_quality",
    "hand_jacobian",
    "in_cone",
    "is_antipodal",
    "isotropy",
    "joint_torques",
    "lcp",
    "limit_surface",
    "load_grasps",
    "load_push",
    "load_scene",
    "min_singular_value",
    "motion_cone",
    "normal_grasp_matrix",
    "push_twist",
    "simulate",
    "simulate_many",
    "simulate_push",
    "stable_pushing",
    "wrench_cone",
    "wrench_ellipsoid_volume",
]
