"""``solve(M, q, method)``: the public entry point of the LCP solvers.

Validates the input once, dispatches to a kernel through the :data:`_METHODS` table, then
re-checks the answer with the certificate of :mod:`contactmech.lcp.certificate`: an answer
whose residual exceeds the tolerance is reported as ``failed_check``, never as a success.

``n = 0`` (empty ``M`` and ``q``) is accepted: the empty ``z`` solves it (so a caller with no
contacts needs no special case).

>>> r = solve([[2, 1], [1, 2]], [-5, -6])
>>> r.success, r.status.value, r.method.value, r.iterations
(True, 'solved', 'lemke', 3)
>>> (r.z * 3).round(12).tolist()
[4.0, 7.0]

Speed: Lemke's method (``lemke``, and the first attempt of ``auto``) runs compiled
(:func:`~contactmech.lcp.lemke_kernels.lemke_certified`: the finiteness check of ``M`` and
``q``, the pivoting and the certificate in one call), and a float64 C-contiguous ``M`` and
``q`` are used as they are, so a call costs a few microseconds beyond the pivots.

Warm start: ``solve(M, q, basis=previous.basis)`` first tries the complementary basis of an
earlier answer (one linear solve and a feasibility check, see
:mod:`contactmech.lcp.lemke_kernels`); if it solves this LCP no pivot is made.

>>> r2 = solve([[2, 1], [1, 2]], [-4, -6], basis=r.basis)
>>> r2.iterations, r2.message
(0, "auto: Lemke's method (warm start from the given basis) solved the LCP (0 pivots)")
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from enum import Enum
from typing import Any

import numpy as np

from contactmech.errors import InputError
from contactmech.lcp.certificate import certificate_kernel
from contactmech.lcp.enumeration import ENUMERATION_MAX_N, enumerate_kernel
from contactmech.lcp.lemke import default_max_pivots
from contactmech.lcp.lemke_kernels import (
    FLAG_M_NOT_FINITE,
    FLAG_Q_NOT_FINITE,
    FLAG_TRIVIAL,
    FLAG_WARM,
    FLAG_WARM_REJECTED,
    FLAG_Z_NOT_FINITE,
    lemke_certified,
)
from contactmech.lcp.pgs import PGS_DEFAULT_MAX_ITERATIONS, pgs_kernel
from contactmech.lcp.policy import (
    AUTO_ENUMERATION_MAX_N,
    AUTO_POLICY,
    Attempt,
    Condition,
    applies,
    covering_vector,
)
from contactmech.lcp.result import (
    CODE_SOLVED,
    STATUS_OF_CODE,
    LCPAlgorithm,
    LCPResult,
    LCPStatus,
    new_result,
)
from contactmech.tolerances import DEFAULT_TOLERANCES

__all__ = ["AUTO_ENUMERATION_MAX_N", "LCPMethod", "solve"]

_WHERE = "lcp.solve"


class LCPMethod(Enum):
    """The methods of :func:`solve`."""

    AUTO = "auto"
    LEMKE = "lemke"
    PGS = "pgs"
    ENUMERATE = "enumerate"


@dataclass(frozen=True)
class _Options:
    tol: float
    covering: np.ndarray | None
    max_pivots: int | None
    omega: float
    max_iterations: int | None
    z0: np.ndarray | None


def solve(
    M: Any, q: Any, method: str | LCPMethod = "auto", basis: Any = None, **options: Any
) -> LCPResult:
    """Solve ``LCP(M, q)``: find ``z >= 0`` with ``w = M z + q >= 0`` and ``z . w = 0``.

    Parameters
    ----------
    M:
        ``(n, n)`` finite real matrix (array or nested lists).
    q:
        ``(n,)`` finite real vector.
    method:
        ``"lemke"`` (Lemke's complementary pivoting with lexicographic tie-breaking; any
        ``M``), ``"pgs"`` (projected Gauss-Seidel/SOR; symmetric PSD or diagonally dominant
        ``M``), ``"enumerate"`` (all ``2^n`` complementary bases, ``n <= 16``; an oracle) or
        ``"auto"``: ``z = 0`` if ``q >= 0``; else Lemke with covering vector ``e``, then with
        two other covering vectors, then PGS if ``M`` is symmetric PSD, then enumeration if
        ``n <= 10`` (the rows of :data:`~contactmech.lcp.policy.AUTO_POLICY`, which the
        compiled simulator follows too); the ``message`` lists every attempt.
    basis:
        ``(n,)`` bool array (lemke, auto): a guess of which ``z_i`` are basic, usually the
        ``basis`` of the answer to a similar LCP (the previous time step). The complementary
        basic solution ``M_BB z_B = -q_B``, ``z_N = 0`` is tried first and returned, without
        pivoting, if ``z_B >= 0`` and ``w_N >= 0``; otherwise Lemke's method runs as usual.
    **options:
        ``tol`` (all methods; relative certificate tolerance, default
        ``DEFAULT_TOLERANCES.lcp``), ``covering`` (lemke, auto: covering vector ``d > 0``,
        default ones), ``max_pivots`` (lemke, auto; default ``max(10000, 100 n)``), ``omega``
        (pgs, auto; relaxation in ``(0, 2)``, default 1), ``max_iterations`` (pgs, auto;
        sweeps, default 10000), ``z0`` (pgs; starting point, default zeros).

    Returns
    -------
    LCPResult
        ``success`` is True only if the relative residual of the certificate is ``<= tol``
        (see :mod:`contactmech.lcp.certificate`).

    Raises
    ------
    InputError
        Naming ``M``, ``q``, ``method``, ``basis`` or the option that is invalid (shapes,
        NaN/Inf, unknown method or option, enumeration with ``n > 16``).
    """
    if not options and basis is None and _plain(M, q):
        # the common call (the time stepper's): no options, float64 C-contiguous arrays
        plain_name = type(method) is str
        if method is _AUTO or (plain_name and method == "auto"):
            first = _lemke(M, q, _DEFAULT_OPTIONS, _NO_COVERING, _LABEL_E, _NO_GUESS, (M, q), True)
            if first.status is _SOLVED:  # (= first.success, without two property calls)
                return first
            return _run_auto(M, q, _DEFAULT_OPTIONS, _NO_GUESS, (M, q), first)
        if method is _LEMKE or (plain_name and method == "lemke"):
            return _lemke(M, q, _DEFAULT_OPTIONS, _NO_COVERING, _LABEL_E, _NO_GUESS, (M, q))
    Mv, qv, checked = _validate_problem(M, q)
    try:
        kind, spec = _SPEC_OF[method]
    except (KeyError, TypeError):
        kind = _parse_method(method)
        spec = _METHODS[kind]
    if options:
        for name, value in options.items():
            if name not in spec.options:
                allowed = ", ".join(sorted(spec.options))
                raise InputError(
                    name,
                    value,
                    f"is not an option of method '{kind.value}' (options: {allowed})",
                    _WHERE,
                )
        opts = _parse_options(options, qv.shape[0])
    else:
        opts = _DEFAULT_OPTIONS
    warm = _NO_GUESS if basis is None else _validate_basis(basis, qv.shape[0], kind)
    if not checked and not spec.lemke_first:
        _check_finite(Mv, M, "M")  # Lemke's compiled call checks this itself
        _check_finite(qv, q, "q")
    return spec.run(Mv, qv, opts, warm, (M, q))


# Module constants for the hot path (an Enum member lookup or hash is a Python-level call).
_SOLVED = LCPStatus.SOLVED
_FAILED_CHECK = LCPStatus.FAILED_CHECK
_AUTO = LCPMethod.AUTO
_LEMKE = LCPMethod.LEMKE


# ---------------------------------------------------------------- validation


def _check_finite(arr: np.ndarray, value: Any, field: str) -> None:
    if not np.isfinite(arr).all():
        raise InputError(field, value, "must be finite (no NaN or Inf)", _WHERE)


def _as_float_array(value: Any, field: str) -> np.ndarray:
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):  # e.g. ragged nested lists
        raise InputError(field, value, "must be an array of numbers", _WHERE) from None
    if raw.dtype.kind not in "fiu":
        raise InputError(field, value, "must be an array of real numbers", _WHERE)
    arr = np.ascontiguousarray(raw, dtype=np.float64)
    _check_finite(arr, value, field)
    return arr


def _plain(M: Any, q: Any) -> bool:
    """``M`` ``(n, n)`` and ``q`` ``(n,)`` are float64 C-contiguous writeable arrays.

    Such arrays are used as they are (their finiteness is then checked later, by the
    compiled Lemke call or by :func:`_check_finite`): this keeps a call cheap.
    """
    return (
        type(M) is np.ndarray
        and type(q) is np.ndarray
        and M.dtype is _FLOAT
        and q.dtype is _FLOAT
        and M.ndim == 2
        and q.ndim == 1
        and M.shape[0] == M.shape[1] == q.shape[0]
        and M.flags.carray  # C-contiguous, aligned and writeable
        and q.flags.carray
    )


def _validate_problem(M: Any, q: Any) -> tuple[np.ndarray, np.ndarray, bool]:
    """``(M, q, finite_checked)`` as float64 C-contiguous writeable arrays (see :func:`_plain`)."""
    if _plain(M, q):
        return M, q, False
    Mv = _as_float_array(M, "M")
    qv = _as_float_array(q, "q")
    if qv.ndim != 1:
        raise InputError("q", q, f"must be a vector of shape (n,), has shape {qv.shape}", _WHERE)
    n = qv.shape[0]
    if Mv.size == 0 and n == 0:
        return np.zeros((0, 0)), np.array(qv), True
    if Mv.ndim != 2 or Mv.shape[0] != Mv.shape[1]:
        raise InputError("M", M, f"must be a square matrix, has shape {Mv.shape}", _WHERE)
    if Mv.shape[0] != n:
        raise InputError(
            "q", q, f"must have {Mv.shape[0]} entries to match M {Mv.shape}, has {n}", _WHERE
        )
    # one array type for the compiled kernels (a read-only array would compile another)
    if not Mv.flags.writeable:
        Mv = Mv.copy()
    if not qv.flags.writeable:
        qv = qv.copy()
    return Mv, qv, True


def _validate_basis(basis: Any, n: int, kind: LCPMethod) -> np.ndarray:
    if not _METHODS[kind].lemke_first:
        raise InputError(
            "basis", basis, f"is a warm start of methods lemke and auto, not '{kind.value}'", _WHERE
        )
    arr = basis if type(basis) is np.ndarray else np.asarray(basis)
    if arr.dtype != np.bool_ or arr.shape != (n,):
        raise InputError(
            "basis",
            basis,
            f"must be a boolean array of shape ({n},) (which z_i are basic), "
            f"has dtype {arr.dtype} and shape {arr.shape}",
            _WHERE,
        )
    if not (arr.flags.c_contiguous and arr.flags.writeable):
        arr = arr.copy()
    return arr


def _parse_method(method: Any) -> LCPMethod:
    if isinstance(method, LCPMethod):
        return method
    try:
        return LCPMethod(method)
    except ValueError:
        names = ", ".join(m.value for m in LCPMethod)
        raise InputError("method", method, f"must be one of {names}", _WHERE) from None


def _positive_int(options: dict[str, Any], name: str) -> int | None:
    value = options.get(name)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise InputError(name, value, "must be an integer >= 1", _WHERE)
    return int(value)


def _float_in(options: dict[str, Any], name: str, default: float, low: float, high: float) -> float:
    value = options.get(name)
    if value is None:
        return default
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise InputError(name, value, "must be a number", _WHERE)
    x = float(value)
    if not low < x < high:
        raise InputError(name, value, f"must lie in ({low:g}, {high:g})", _WHERE)
    return x


def _vector(options: dict[str, Any], name: str, n: int, positive: bool) -> np.ndarray | None:
    value = options.get(name)
    if value is None:
        return None
    v = _as_float_array(value, name)
    if v.shape != (n,):
        raise InputError(name, value, f"must have shape ({n},), has shape {v.shape}", _WHERE)
    if positive and not np.all(v > 0.0):
        raise InputError(name, value, "must have every entry > 0", _WHERE)
    return v if v.flags.writeable else v.copy()


def _parse_options(options: dict[str, Any], n: int) -> _Options:
    return _Options(
        tol=_float_in(options, "tol", DEFAULT_TOLERANCES.lcp, 0.0, 1.0),
        covering=_vector(options, "covering", n, positive=True),
        max_pivots=_positive_int(options, "max_pivots"),
        omega=_float_in(options, "omega", 1.0, 0.0, 2.0),
        max_iterations=_positive_int(options, "max_iterations"),
        z0=_vector(options, "z0", n, positive=False),
    )


_FLOAT = np.dtype(np.float64)
_DEFAULT_OPTIONS = _parse_options({}, 0)
_NO_GUESS = np.zeros(0, dtype=np.bool_)
_NO_COVERING = np.zeros(0)

# ---------------------------------------------------------------- result assembly

_A_LEMKE = LCPAlgorithm.LEMKE
_A_TRIVIAL = LCPAlgorithm.TRIVIAL
_UNIT = {
    _A_LEMKE: ("pivot", "pivots"),
    LCPAlgorithm.PGS: ("sweep", "sweeps"),
    LCPAlgorithm.ENUMERATE: ("basis tried", "bases tried"),
    _A_TRIVIAL: ("step", "steps"),
}

_OUTCOME = {
    LCPStatus.SOLVED: "solved the LCP",
    LCPStatus.RAY_TERMINATION: "ended on a secondary ray",
    LCPStatus.ITERATION_LIMIT: "reached its iteration limit",
    LCPStatus.NO_SOLUTION_FOUND: "found no solving complementary basis: no solution",
    LCPStatus.UNSUITABLE: "does not apply: M has a diagonal entry <= 0",
    LCPStatus.DIVERGED: "diverged (M does not suit PGS)",
}

_OUTCOME_OF_CODE = tuple(_OUTCOME[status] for status in STATUS_OF_CODE)

_NOT_FINITE = "; the iterate was not finite and was replaced by zeros"


def _result(
    z: np.ndarray,
    w: np.ndarray,
    basis: np.ndarray,
    code: int,
    iterations: int,
    r: float,
    rho: float,
    proj: float,
    replaced: bool,
    method: LCPAlgorithm,
    label: str,
    tol: float,
    success_prefix: str = "",
) -> LCPResult:
    """Assemble the frozen result from the kernel's answer and its certificate.

    ``r, rho, proj`` are the certificate (residual, relative residual, projection error);
    ``success_prefix`` starts the message of a successful answer (``auto``'s ``"auto: "``).
    """
    status = STATUS_OF_CODE[code]
    message = f"{label} {_OUTCOME_OF_CODE[code]} ({iterations} {_UNIT[method][iterations != 1]})"
    if replaced:
        status = _FAILED_CHECK if code == CODE_SOLVED else status
        message += _NOT_FINITE
    if status is _SOLVED and not rho <= tol:
        status = _FAILED_CHECK
        message += f"; but the certificate failed: relative residual {rho:.3g} > {tol:.3g}"
    if status is _SOLVED and success_prefix:
        message = success_prefix + message
    if z.flags.writeable:
        z.setflags(write=False)
        w.setflags(write=False)
    basis.setflags(write=False)
    return new_result(z, w, status, message, iterations, r, rho, proj, tol, method, basis)


def _finish(
    M: np.ndarray,
    q: np.ndarray,
    z: np.ndarray,
    code: int,
    iterations: int,
    method: LCPAlgorithm,
    label: str,
    tol: float,
) -> LCPResult:
    """Re-check a (non-Lemke) kernel's answer and assemble the result; basis ``z > 0``."""
    replaced = not np.isfinite(z).all()
    z = np.zeros_like(q) if replaced else z.copy()
    w = np.empty(q.shape[0])
    r, rho, proj = certificate_kernel(M, q, z, w)
    basis = z > 0.0
    return _result(z, w, basis, code, int(iterations), r, rho, proj, replaced, method, label, tol)


# ---------------------------------------------------------------- methods


_LABEL_E = "Lemke's method (covering vector e)"
_LABEL_GIVEN = "Lemke's method (given covering vector)"


def _lemke(
    M: np.ndarray,
    q: np.ndarray,
    o: _Options,
    d: np.ndarray,
    label: str,
    warm: np.ndarray,
    given: tuple[Any, Any],
    auto: bool = False,
) -> LCPResult:
    """One compiled Lemke solve (``auto``: the first attempt of method ``auto``)."""
    n = q.shape[0]
    limit = o.max_pivots if o.max_pivots is not None else default_max_pivots(n)
    zw, basis = np.empty(2 * n), np.empty(n, dtype=np.bool_)
    code, pivots, r, rho, proj, flags = lemke_certified(M, q, d, limit, warm, zw, basis)
    zw.setflags(write=False)  # z and w, its views, are read-only too
    z, w = zw[:n], zw[n:]
    if not flags and code == CODE_SOLVED and rho <= o.tol:  # the common case (>= 2 pivots)
        basis.setflags(write=False)
        message = f"{'auto: ' if auto else ''}{label} solved the LCP ({pivots} pivots)"
        return new_result(z, w, _SOLVED, message, pivots, r, rho, proj, o.tol, _A_LEMKE, basis)
    method = _A_LEMKE
    prefix = "auto: " if auto else ""
    if flags:
        if flags & (FLAG_M_NOT_FINITE | FLAG_Q_NOT_FINITE):
            field, value = ("M", given[0]) if flags & FLAG_M_NOT_FINITE else ("q", given[1])
            raise InputError(field, value, "must be finite (no NaN or Inf)", _WHERE)
        if flags & FLAG_TRIVIAL and auto:
            method, label, prefix = _A_TRIVIAL, "z = 0", ""
        elif flags & FLAG_WARM:
            label = "Lemke's method (warm start from the given basis)"
        elif flags & FLAG_WARM_REJECTED:
            label = label[:-1] + ", after the given basis failed its check)"
    replaced = bool(flags & FLAG_Z_NOT_FINITE)
    result = _result(
        z, w, basis, code, pivots, r, rho, proj, replaced, method, label, o.tol, prefix
    )
    if method is _A_TRIVIAL:
        return dataclasses.replace(result, message="q >= 0, so z = 0 solves the LCP")
    return result


def _run_lemke(
    M: np.ndarray, q: np.ndarray, o: _Options, warm: np.ndarray, given: tuple[Any, Any]
) -> LCPResult:
    if o.covering is None:
        return _lemke(M, q, o, _NO_COVERING, _LABEL_E, warm, given)
    return _lemke(M, q, o, o.covering, _LABEL_GIVEN, warm, given)


def _run_pgs(
    M: np.ndarray, q: np.ndarray, o: _Options, warm: np.ndarray, given: tuple[Any, Any]
) -> LCPResult:
    n = q.shape[0]
    start = np.zeros(n) if o.z0 is None else o.z0
    limit = o.max_iterations if o.max_iterations is not None else PGS_DEFAULT_MAX_ITERATIONS
    z, code, sweeps = pgs_kernel(M, q, start, o.omega, o.tol, limit)
    return _finish(M, q, z, code, sweeps, LCPAlgorithm.PGS, f"PGS (omega = {o.omega:g})", o.tol)


def _run_enumerate(
    M: np.ndarray, q: np.ndarray, o: _Options, warm: np.ndarray, given: tuple[Any, Any]
) -> LCPResult:
    n = q.shape[0]
    if n > ENUMERATION_MAX_N:
        raise InputError(
            "M",
            f"shape {M.shape}",
            f"enumeration is limited to n <= {ENUMERATION_MAX_N}",
            _WHERE,
        )
    z, code, tried = enumerate_kernel(M, q, o.tol)
    return _finish(M, q, z, code, tried, LCPAlgorithm.ENUMERATE, "enumeration", o.tol)


def _looks_symmetric_psd(M: np.ndarray, tol: float) -> bool:
    scale = max(1.0, float(np.max(np.abs(M))))
    if not np.allclose(M, M.T, rtol=0.0, atol=tol * scale):
        return False
    return bool(np.min(np.linalg.eigvalsh(0.5 * (M + M.T))) >= -tol * scale)


def _attempt(
    M: np.ndarray,
    q: np.ndarray,
    o: _Options,
    warm: np.ndarray,
    given: tuple[Any, Any],
    attempt: Attempt,
) -> LCPResult:
    """Run one row of :data:`~contactmech.lcp.policy.AUTO_POLICY` (not the first)."""
    if attempt.algorithm is LCPAlgorithm.PGS:
        return _run_pgs(M, q, o, warm, given)
    if attempt.algorithm is LCPAlgorithm.ENUMERATE:
        return _run_enumerate(M, q, o, warm, given)
    d = np.empty(q.shape[0])
    covering_vector(int(attempt.covering), d)
    return _lemke(M, q, o, d, attempt.label, warm if attempt.warm else _NO_GUESS, given)


def _run_auto(
    M: np.ndarray,
    q: np.ndarray,
    o: _Options,
    warm: np.ndarray,
    given: tuple[Any, Any],
    first: LCPResult | None = None,
) -> LCPResult:
    """``auto``: the rows of :data:`~contactmech.lcp.policy.AUTO_POLICY` in order (``first``:
    the answer of its first row, if already run)."""
    n = q.shape[0]
    if first is None:
        if o.covering is None:
            first = _lemke(M, q, o, _NO_COVERING, _LABEL_E, warm, given, auto=True)
        else:
            first = _lemke(M, q, o, o.covering, _LABEL_GIVEN, warm, given, auto=True)
        if first.success:  # also q >= 0 (method "trivial")
            return first
    attempts = [first]
    symmetric: bool | None = None  # decided when a row needs it
    for attempt in AUTO_POLICY[1:]:
        if attempt.condition is Condition.SYMMETRIC_PSD and symmetric is None:
            symmetric = _looks_symmetric_psd(M, o.tol)
        if not applies(int(attempt.condition), n, bool(symmetric)):
            continue
        attempts.append(_attempt(M, q, o, warm, given, attempt))
        last = attempts[-1]
        if last.success or (attempt.conclusive and last.status is LCPStatus.NO_SOLUTION_FOUND):
            return _summarise(attempts, last)
    return _summarise(attempts, attempts[0])


def _summarise(attempts: list[LCPResult], chosen: LCPResult) -> LCPResult:
    """``chosen`` with a message listing every attempt of ``auto``."""
    tried = "; then ".join(a.message for a in attempts)
    return dataclasses.replace(chosen, message=f"auto tried: {tried}")


_Runner = Callable[[np.ndarray, np.ndarray, _Options, np.ndarray, tuple[Any, Any]], LCPResult]


@dataclass(frozen=True)
class _MethodSpec:
    run: _Runner
    options: frozenset[str]
    lemke_first: bool = False
    """Lemke's compiled call comes first (it checks that ``M`` and ``q`` are finite)."""


_METHODS: dict[LCPMethod, _MethodSpec] = {
    LCPMethod.LEMKE: _MethodSpec(_run_lemke, frozenset({"tol", "covering", "max_pivots"}), True),
    LCPMethod.PGS: _MethodSpec(_run_pgs, frozenset({"tol", "omega", "max_iterations", "z0"})),
    LCPMethod.ENUMERATE: _MethodSpec(_run_enumerate, frozenset({"tol"})),
    LCPMethod.AUTO: _MethodSpec(
        _run_auto, frozenset({"tol", "covering", "max_pivots", "omega", "max_iterations"}), True
    ),
}

_SPEC_OF: dict[Any, tuple[LCPMethod, _MethodSpec]] = {
    key: (kind, spec) for kind, spec in _METHODS.items() for key in (kind.value, kind)
}
