"""Mixed-integer MPC of pushing: the contact mode of every step a binary (big-M), one MIQP.

The optional variant of Hogan & Rodriguez (WAFR 2016, their MIQP formulation) beside the
family of modes (:mod:`~contactmech.control.push.mpc`): over the horizon each step ``k`` has
three binaries ``δ_k = (δ_stick, δ_up, δ_down)``, ``Σ δ_k = 1``, and every mode's dynamics and
motion-cone rows hold only when its binary is 1 (big-M relaxations, ``M_DYNAMICS`` for the
dynamics rows, ``M_CONE`` for the cone rows) ::

    |x̃_{k+1} - x̃_k - h (A_kj x̃_k + B_kj ũ_k) - e_kj| <= M (1 - δ_kj)
    sticking: v_t - γ_up v_n <= M (1 - δ_k,stick),  v_t - γ_down v_n >= -M (1 - δ_k,stick)
    up: v_t - γ_up v_n >= -M (1 - δ_k,up);  down: v_t - γ_down v_n <= M (1 - δ_k,down)

with the linearisations and cost of the family of modes (``R_p`` on ``ṗ_y`` at every step).
Solved by Bonmin's branch and bound through CasADi (``casadi.nlpsol('bonmin')``), built once
with the constraint matrix's values as parameters. It needs casadi with its bonmin plugin:
without it :class:`MixedIntegerMPC` raises an :class:`~contactmech.errors.InputError` that
says so (``method: fom`` needs neither). Branch and bound over ``3^N`` mode sequences is slow:
a time limit (``TIME_LIMIT`` s per step) keeps the best sequence found.
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
import time
from collections.abc import Iterator
from typing import Any

import numpy as np
from scipy import sparse

from contactmech.control.push.mpc import (
    MODES,
    QP_RESIDUAL_TOLERANCE,
    MPCMethod,
    MPCSettings,
    MPCStatus,
    MPCStep,
    wrap_angle,
)
from contactmech.control.push.reference import PushReference
from contactmech.errors import InputError
from contactmech.pushing.pusher_slider import PusherSlider, PusherSliderMode
from contactmech.validation import finite_array

__all__ = ["M_CONE", "M_DYNAMICS", "TIME_LIMIT", "MixedIntegerMPC", "miqp_available"]

#: Big-M of the dynamics rows (state units per step) and of the motion-cone rows (m/s).
M_DYNAMICS = 0.1
M_CONE = 0.5
#: Bonmin's time limit per control step (s).
TIME_LIMIT = 5.0
#: Bonmin's algorithm: NLP-based branch and bound (the most reliable of its four here).
ALGORITHM = "B-BB"
_BLOCK = 9  # per step: ũ_k (2), x̃_{k+1} (4), δ_k (3)


def miqp_available() -> bool:
    """Whether casadi with its bonmin plugin is installed."""
    try:
        import casadi
    except ImportError:
        return False
    return bool(casadi.has_nlpsol("bonmin"))


@contextlib.contextmanager
def _quiet_stdout() -> Iterator[None]:
    """Silence C-level writes to file descriptor 1 (Bonmin prints its node log there)."""
    sys.stdout.flush()
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # no real stdout: nothing to silence
        yield
        return
    saved = os.dup(fd)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), fd)
            yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)


class MixedIntegerMPC:
    """The mixed-integer controller (module docstring): ``control(t, state) -> MPCStep``."""

    def __init__(
        self, model: PusherSlider, reference: PushReference, settings: MPCSettings | None = None
    ) -> None:
        if not miqp_available():
            raise InputError(
                "method",
                "miqp",
                "needs a MIQP solver: casadi with its bonmin plugin (pip install casadi); "
                "use method: fom",
            )
        import casadi

        self.model = model
        self.reference = reference
        self.settings = settings if settings is not None else MPCSettings()
        n = self.settings.horizon
        half = self.settings.face_margin * 0.5 * (model.face.high - model.face.low)
        self.p_bounds = (model.face.low + half, model.face.high - half)
        self._rows, self._cols = self._pattern(n)
        self.m = int(self._rows.max()) + 1
        ids = np.arange(1, len(self._rows) + 1, dtype=float)
        csc = sparse.coo_matrix((ids, (self._rows, self._cols)), shape=(self.m, _BLOCK * n)).tocsc()
        self._perm = csc.data.astype(int) - 1
        pattern = casadi.Sparsity(
            self.m, _BLOCK * n, csc.indptr.astype(int).tolist(), csc.indices.astype(int).tolist()
        )
        a_sym = casadi.SX.sym("A", pattern)
        w = casadi.SX.sym("w", _BLOCK * n)
        q_sym = casadi.SX.sym("q", _BLOCK * n)
        p_matrix = casadi.DM(self._cost_matrix(n))
        objective = 0.5 * casadi.bilin(p_matrix, w, w) + casadi.dot(q_sym, w)
        discrete = [False] * (_BLOCK * n)
        for k in range(n):
            for j in range(3):
                discrete[_BLOCK * k + 6 + j] = True
        options: dict[str, Any] = {
            "discrete": discrete,
            "print_time": False,
            "bonmin": {
                "bb_log_level": 0,
                "nlp_log_level": 0,
                "print_level": 0,
                "sb": "yes",
                "time_limit": TIME_LIMIT,
                "algorithm": ALGORITHM,
                "hessian_constant": "yes",
                "jac_c_constant": "yes",
                "jac_d_constant": "yes",
            },
        }
        params = casadi.vertcat(a_sym.nz[:], q_sym)  # the nonzeros in CCS order, then q
        self._solver = casadi.nlpsol(
            "push_miqp",
            "bonmin",
            {"x": w, "f": objective, "g": casadi.mtimes(a_sym, w), "p": params},
            options,
        )
        self._guess = np.zeros(_BLOCK * n)

    # ---------------------------------------------------------------- structure

    @staticmethod
    def _pattern(n: int) -> tuple[np.ndarray, np.ndarray]:
        """COO rows and columns: per step 3 modes x 4 dynamics rows x (upper, lower), 4 cone
        rows, the mode sum."""
        rows: list[int] = []
        cols: list[int] = []
        r = 0
        for k in range(n):
            iu, ix1, idl = _BLOCK * k, _BLOCK * k + 2, _BLOCK * k + 6
            ix0 = _BLOCK * (k - 1) + 2
            for j in range(3):
                for _side in range(2):
                    for i in range(4):
                        rows.append(r)
                        cols.append(ix1 + i)
                        if k > 0:
                            rows += [r] * 4
                            cols += [ix0 + c for c in range(4)]
                        rows += [r] * 2
                        cols += [iu, iu + 1]
                        rows.append(r)
                        cols.append(idl + j)
                        r += 1
            for _ in range(4):  # cone rows: stick-up, stick-down, up, down
                rows += [r, r]
                cols += [iu, iu + 1]
                if k > 0:
                    rows.append(r)
                    cols.append(ix0 + 3)
                rows.append(r)
                cols.append(idl)  # placeholder column, set per row below
                r += 1
            rows += [r, r, r]
            cols += [idl, idl + 1, idl + 2]
            r += 1
        rows_a, cols_a = np.array(rows), np.array(cols)
        # the cone rows' binary: stick, stick, up, down
        k_rows = 24 + 4 + 1
        for k in range(n):
            base = k * k_rows + 24
            for c, j in enumerate((0, 0, 1, 2)):
                sel = np.nonzero(rows_a == base + c)[0][-1]
                cols_a[sel] = _BLOCK * k + 6 + j
        return rows_a, cols_a

    def _cost_matrix(self, n: int) -> np.ndarray:
        """``P`` of ``½ wᵀ P w``: ``2 R``, ``2 Q`` (``2 Q_N`` last), ``R_p / h²`` on ``Δp_y``."""
        s = self.settings
        p = np.zeros((_BLOCK * n, _BLOCK * n))
        slip = float(s.R[2]) / s.dt**2
        for k in range(n):
            iu, ix = _BLOCK * k, _BLOCK * k + 2
            p[iu : iu + 2, iu : iu + 2] += np.diag(2.0 * s.R[:2])
            p[ix : ix + 4, ix : ix + 4] += np.diag(2.0 * (s.Q if k + 1 < n else s.Q_N))
            p[ix + 3, ix + 3] += 2.0 * slip
            if k > 0:  # (p_{k+1} - p_k)²
                prev = _BLOCK * (k - 1) + 2 + 3
                p[prev, prev] += 2.0 * slip
                p[prev, ix + 3] -= 2.0 * slip
                p[ix + 3, prev] -= 2.0 * slip
        return p

    # ---------------------------------------------------------------- one step

    def _data(
        self, t: float, x0: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """COO values, ``lbg``, ``ubg``, ``q``, ``lbx``, ``ubx`` at time ``t``."""
        s, n, h = self.settings, self.settings.horizon, self.settings.dt
        xs, us = self.reference.at(t + h * np.arange(n + 1))
        lin = [self.model.linearize(xs[:n], us[:n], mode) for mode in MODES]
        b_st = lin[0][1]
        gu, gd, dgu, dgd = self.model.cone_slopes(xs[:n, 3])
        eye = np.eye(4)
        values: list[float] = []
        lbg: list[float] = []
        ubg: list[float] = []
        for k in range(n):
            for j in range(3):
                a, b = lin[j][0][k], lin[j][1][k]
                e = h * (b - b_st[k]) @ us[k]
                if k == 0:
                    e = e + (eye + h * a) @ x0
                for sign in (1.0, -1.0):  # upper: row + M δ <= e + M; lower: row - M δ >= e - M
                    for i in range(4):
                        values.append(1.0)
                        if k > 0:
                            values += list(-(eye[i] + h * a[i]))
                        values += list(-h * b[i])
                        values.append(sign * M_DYNAMICS)
                        if sign > 0:
                            lbg.append(-math.inf)
                            ubg.append(float(e[i]) + M_DYNAMICS)
                        else:
                            lbg.append(float(e[i]) - M_DYNAMICS)
                            ubg.append(math.inf)
            vn, vt = us[k]
            for g, dg, sign in ((gu, dgu, 1.0), (gd, dgd, -1.0), (gu, dgu, -1.0), (gd, dgd, 1.0)):
                offset = vt - g[k] * vn
                values += [-g[k], 1.0]
                if k > 0:
                    values.append(-dg[k] * vn)
                else:
                    offset += -dg[k] * vn * x0[3]
                # sign +1: row <= -offset (+ M (1 - δ)); sign -1: row >= -offset (- M (1 - δ))
                values.append(sign * M_CONE)
                if sign > 0:
                    lbg.append(-math.inf)
                    ubg.append(-offset + M_CONE)
                else:
                    lbg.append(-offset - M_CONE)
                    ubg.append(math.inf)

            values += [1.0, 1.0, 1.0]
            lbg.append(1.0)
            ubg.append(1.0)
        lbx = np.full(_BLOCK * n, -math.inf)
        ubx = np.full(_BLOCK * n, math.inf)
        for k in range(n):
            iu, ix = _BLOCK * k, _BLOCK * k + 2
            lbx[iu : iu + 2] = [-us[k, 0], -s.v_max - us[k, 1]]
            ubx[iu : iu + 2] = [s.v_max - us[k, 0], s.v_max - us[k, 1]]
            lbx[ix + 3] = self.p_bounds[0] - xs[k + 1, 3]
            ubx[ix + 3] = self.p_bounds[1] - xs[k + 1, 3]
            lbx[ix + 4 : ix + 7] = 0.0
            ubx[ix + 4 : ix + 7] = 1.0
        q = np.zeros(_BLOCK * n)
        q[5] = -2.0 * float(s.R[2]) / h**2 * x0[3]
        return np.array(values), np.array(lbg), np.array(ubg), q, lbx, ubx

    def control(self, t: float, state: Any) -> MPCStep:
        """Solve the MIQP at time ``t`` for the measured ``state`` ``(4,)``."""
        x = finite_array(state, "state", shape=(4,))
        ref, u_nom = self.reference.at([t])
        x0 = x - ref[0]
        x0[2] = float(wrap_angle(x0[2]))
        n = self.settings.horizon
        start = time.perf_counter()
        values, lbg, ubg, q, lbx, ubx = self._data(t, x0)
        params = np.concatenate([values[self._perm], q])
        with _quiet_stdout():
            sol = self._solver(
                x0=np.clip(self._guess, lbx, ubx), p=params, lbg=lbg, ubg=ubg, lbx=lbx, ubx=ubx
            )
        stats = self._solver.stats()
        elapsed = time.perf_counter() - start
        z = np.asarray(sol["x"]).ravel()
        a = sparse.coo_matrix((values, (self._rows, self._cols)), shape=(self.m, _BLOCK * n))
        az = a @ z
        residual = float(
            max(np.max(lbg - az, initial=0.0), np.max(az - ubg, initial=0.0))
            + np.max(np.abs(z - np.round(z))[np.tile(np.arange(_BLOCK) >= 6, n)], initial=0.0)
        )
        # an incumbent left by the time limit is used too when it re-checks (feasible, integral)
        ok = bool(np.all(np.isfinite(z))) and residual <= QP_RESIDUAL_TOLERANCE
        iterations = int(stats.get("iter_count", 0) or 0)
        if not ok:
            return MPCStep(
                u=np.clip(u_nom[0], [0.0, -self.settings.v_max], self.settings.v_max),
                mode=PusherSliderMode.STICKING,
                costs=np.full(3, np.inf),
                predicted=np.tile(x, (n + 1, 1)),
                solve_time=elapsed,
                status=MPCStatus.FALLBACK,
                message=f"MIQP not solved ({stats.get('return_status')}): nominal input",
                iterations=iterations,
                residual=residual,
                tolerance=QP_RESIDUAL_TOLERANCE,
                method=MPCMethod.MIQP,
            )
        self._guess = np.concatenate([z[_BLOCK:], z[-_BLOCK:]])
        blocks = z.reshape(n, _BLOCK)
        j = int(np.argmax(blocks[0, 6:]))
        costs = np.full(3, np.inf)
        costs[j] = float(sol["f"])
        xs, _ = self.reference.at(t + self.settings.dt * np.arange(n + 1))
        u = np.clip(u_nom[0] + blocks[0, :2], [0.0, -self.settings.v_max], self.settings.v_max)
        return MPCStep(
            u=u,
            mode=MODES[j],
            costs=costs,
            predicted=xs + np.vstack([x0, blocks[:, 2:6]]),
            solve_time=elapsed,
            status=MPCStatus.SOLVED,
            message=f"MIQP (bonmin): first mode {MODES[j].value}",
            iterations=iterations,
            residual=residual,
            tolerance=QP_RESIDUAL_TOLERANCE,
            method=MPCMethod.MIQP,
        )
