"""Grasp analysis (notes §2.2): grasp matrices, form and force closure, antipodal grasps."""

from contactmech.grasp.antipodal import antipodal_margin, is_antipodal
from contactmech.grasp.batch import (
    BATCH_METHODS,
    BATCH_STATUSES,
    BatchClosureResult,
    force_closure_batch,
    form_closure_batch,
)
from contactmech.grasp.closure import (
    ClosureMethod,
    ClosureResult,
    ClosureStatus,
    force_closure,
    form_closure,
)
from contactmech.grasp.matrix import grasp_matrix, normal_grasp_matrix
from contactmech.grasp.model import Grasp

__all__ = [
    "BATCH_METHODS",
    "BATCH_STATUSES",
    "BatchClosureResult",
    "ClosureMethod",
    "ClosureResult",
    "ClosureStatus",
    "Grasp",
    "antipodal_margin",
    "force_closure",
    "force_closure_batch",
    "form_closure",
    "form_closure_batch",
    "grasp_matrix",
    "is_antipodal",
    "normal_grasp_matrix",
]
