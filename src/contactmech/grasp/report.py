"""One call that answers every question of notes §2.2 about a grasp, as plain data.

Used by the ``contactmech grasp`` command and the demo; handy in notebooks too.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from contactmech.grasp.antipodal import is_antipodal
from contactmech.grasp.closure import ClosureResult, force_closure, form_closure
from contactmech.grasp.matrix import analysis_matrices, matrix_rank
from contactmech.grasp.model import Grasp
from contactmech.tolerances import DEFAULT_TOLERANCES, Tolerances

__all__ = ["GraspReport", "analyze_grasp"]


@dataclass(frozen=True, kw_only=True)
class GraspReport:
    """Form closure, force closure (polyhedral and exact), ranks and the antipodal test."""

    grasp: Grasp
    rank_G: int
    rank_Gn: int
    form_closure: ClosureResult
    force_closure: ClosureResult
    force_closure_exact: ClosureResult
    antipodal: bool | None

    def to_dict(self) -> dict[str, Any]:
        """The JSON shape of ``contactmech grasp --json`` for this grasp."""

        def closure(r: ClosureResult) -> dict[str, Any]:
            return {
                "closed": r.closed,
                "d_star": r.d_star,
                "method": r.method.value,
                "status": r.status.value,
                "message": r.message,
                "tolerance": r.tolerance,
            }

        return {
            "name": self.grasp.name,
            "dimension": self.grasp.dim,
            "num_contacts": self.grasp.num_contacts,
            "rank_G": self.rank_G,
            "rank_Gn": self.rank_Gn,
            "form_closure": closure(self.form_closure),
            "force_closure": closure(self.force_closure),
            "force_closure_exact": closure(self.force_closure_exact),
            "antipodal": self.antipodal,
        }


def analyze_grasp(grasp: Grasp, tolerances: Tolerances = DEFAULT_TOLERANCES) -> GraspReport:
    """Run every test on ``grasp``.

    ``rank_G`` is the rank the force-closure test used: that of ``G`` restricted to the
    components the contacts can transmit (no tangential columns when ``mu = 0``, no torsion
    column without torsion), on the normalised matrices of
    :func:`~contactmech.grasp.matrix.analysis_matrices`. ``rank_Gn`` is that of ``G_n``,
    as used by form closure.

    >>> from contactmech import Contact
    >>> pinch = Grasp([Contact([-1, 0], [1, 0], mu=0.5), Contact([1, 0], [-1, 0], mu=0.5)])
    >>> r = analyze_grasp(pinch)
    >>> r.rank_G, r.rank_Gn, r.form_closure.closed, r.force_closure.closed, r.antipodal
    (3, 1, False, True, True)
    >>> ice = Grasp([Contact([-1, 0], [1, 0], mu=1.0), Contact([1, 0], [-1, 0], mu=0.0)])
    >>> r = analyze_grasp(ice)
    >>> r.rank_G, r.force_closure.rank, r.force_closure.closed, r.antipodal
    (2, 2, False, False)
    """
    am = analysis_matrices(grasp, tolerances)
    rank_g = matrix_rank(am.G[:, am.transmitted], tolerances.rank)
    rank_gn = matrix_rank(am.Gn, tolerances.rank)
    antipodal = None
    if grasp.num_contacts == 2:
        antipodal = is_antipodal(grasp.contacts[0], grasp.contacts[1], tolerances)
    return GraspReport(
        grasp=grasp,
        rank_G=rank_g,
        rank_Gn=rank_gn,
        form_closure=form_closure(grasp, tolerances),
        force_closure=force_closure(grasp, tolerances=tolerances),
        force_closure_exact=force_closure(grasp, exact=True, tolerances=tolerances),
        antipodal=antipodal,
    )
