"""Linear complementarity problems: find ``z >= 0`` with ``w = M z + q >= 0``, ``z . w = 0``.

- :func:`solve` (methods ``lemke``, ``pgs``, ``enumerate``, ``auto``) returns a frozen
  :class:`LCPResult` whose answer has been re-checked (:mod:`.certificate`), with the final
  complementary ``basis``; ``solve(M, q, basis=previous.basis)`` tries that basis first
  (a warm start for the LCPs of successive time steps).
- :func:`read_siconos` reads the dense ``.dat`` test problems of Siconos (column-major).
- :func:`murty_problem` builds Murty's example on which Lemke's method needs ``2^n`` pivots.
- The kernels :func:`lemke_kernel`, :func:`pgs_kernel`, :func:`enumerate_kernel` are pure
  functions on arrays returning ``(z, code, iterations)``. :func:`lemke_warm_kernel` is the
  numba-compiled Lemke that ``solve`` runs (same pivots as the reference ``lemke_kernel``),
  callable from Python and from other compiled code; it returns ``(z, code, pivots, basis)``
  and takes a warm-start basis.

>>> from contactmech import lcp
>>> lcp.solve([[1.0]], [-2.0]).z.tolist()
[2.0]
"""

from __future__ import annotations

from contactmech.lcp.certificate import lcp_residual, projection_error
from contactmech.lcp.enumeration import enumerate_kernel
from contactmech.lcp.lemke import lemke_kernel
from contactmech.lcp.lemke_kernels import lemke_compiled as lemke_compiled
from contactmech.lcp.lemke_kernels import lemke_warm_kernel
from contactmech.lcp.pgs import pgs_kernel
from contactmech.lcp.problem import LCPProblem, murty_problem
from contactmech.lcp.result import LCPAlgorithm, LCPResult, LCPStatus
from contactmech.lcp.siconos import read_siconos
from contactmech.lcp.solve import LCPMethod, solve

__all__ = [
    "LCPAlgorithm",
    "LCPMethod",
    "LCPProblem",
    "LCPResult",
    "LCPStatus",
    "enumerate_kernel",
    "lcp_residual",
    "lemke_kernel",
    "lemke_warm_kernel",
    "murty_problem",
    "pgs_kernel",
    "projection_error",
    "read_siconos",
    "solve",
]
