"""``simulate`` through the compiled step: the Python side of :mod:`.step_kernels`.

:func:`simulate_packed` takes the arguments of :func:`~.simulate.simulate`, makes the same
checks (step cap, overlap warning), packs the scene once
(:func:`~.detection_kernels.pack_geometry`), runs :func:`~.step_kernels.run_kernel` over
preallocated arrays (in chunks only when a progress callback is given) and returns the same
:class:`~.simulate.Trajectory` as the reference loop.
With sensors (:mod:`.sensors`) it steps one step per call and records each step's contacts and
impulses from the kernel's buffers. :func:`is_packable` says which scenes it takes;
``simulate(engine="auto")`` uses it.

>>> from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
>>> ground = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.5)
>>> box = Body("box", Shape.box(0.2, 0.1), mass=1.0, position=[0, 0.05], velocity=[1, 0])
>>> traj = simulate_packed(Scene((box,), (ground,), timestep=0.01, duration=0.5))
>>> traj.steps, traj.lcp_failures, round(float(traj.poses[-1, 0, 0]), 3)
(50, 0, 0.097)
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from contactmech.dynamics.detection_kernels import detect_contacts_packed, pack_geometry
from contactmech.dynamics.island_kernels import CODE_FAILED_CHECK
from contactmech.dynamics.nsgs import METHOD_OF_CODE
from contactmech.dynamics.sensors import scene_sensor_log
from contactmech.dynamics.simulate import (
    MAX_MESSAGES,
    MAX_STEPS,
    Scene,
    StepLog,
    Trajectory,
    energy,
    initial_overlaps,
    step_count,
)
from contactmech.dynamics.step_kernels import (
    P_BETA,
    P_CONTACT_DISTANCE,
    P_DENSE_MAX,
    P_GX,
    P_GY,
    P_H,
    P_MAX_SWEEPS,
    P_NSGS_MIN,
    P_NSGS_TOL,
    P_THRESHOLD,
    P_TOL,
    S_FAILED_STEPS,
    S_FAILURES,
    S_LOGGED,
    S_MAX_SIZE,
    run_kernel,
)
from contactmech.lcp import LCPMethod
from contactmech.lcp.policy import DENSE_MAX_CONTACTS, NSGS_MIN_CONTACTS
from contactmech.lcp.result import STATUS_OF_CODE, LCPStatus
from contactmech.tolerances import DEFAULT_TOLERANCES

__all__ = ["is_packable", "run_packed", "simulate_packed"]

_STATUS = [status.value for status in STATUS_OF_CODE]
_STATUS += [LCPStatus.FAILED_CHECK.value] * (CODE_FAILED_CHECK + 1 - len(_STATUS))


def _params(scene: Scene) -> np.ndarray:
    p = np.zeros(11)
    p[P_H] = scene.timestep
    p[P_GX], p[P_GY] = scene.gravity
    p[P_CONTACT_DISTANCE] = scene.contact_distance
    p[P_THRESHOLD] = scene.restitution_threshold
    p[P_BETA] = scene.baumgarte
    p[P_TOL] = DEFAULT_TOLERANCES.lcp  # Lemke's certificate
    p[P_NSGS_TOL] = scene.settings.lcp_tolerance
    p[P_MAX_SWEEPS] = scene.settings.lcp_max_iterations
    p[P_NSGS_MIN] = NSGS_MIN_CONTACTS
    p[P_DENSE_MAX] = DENSE_MAX_CONTACTS
    return p


def is_packable(scene: Scene) -> bool:
    """Whether the compiled step covers ``scene``: it takes every shape and static geometry
    of :mod:`.stewart_trinkle`; the LCP method must be ``auto`` (other methods and callables run the
    reference step); scenes with robot arms run the compiled robot step of
    :mod:`.robot_packed` instead (its :func:`~.robot_packed.robot_compile_reason`)."""
    return scene.lcp_method is LCPMethod.AUTO and not scene.robots


def simulate_packed(
    scene: Scene,
    duration: float | None = None,
    on_step: Callable[[int], None] | None = None,
    max_steps: int = MAX_STEPS,
    chunk: int = 0,
) -> Trajectory:
    """:func:`~contactmech.dynamics.simulate.simulate` through :func:`run_kernel` (the same
    arguments, checks, warnings and :class:`Trajectory`).

    With ``on_step`` the run goes in chunks (``chunk`` steps each, or by default as many as
    take about 0.25 s) and ``on_step(i)`` is called for each step ``i`` of a chunk once the
    chunk is done; without it the whole run is one compiled call.
    """
    return run_packed(scene, duration, on_step, max_steps, chunk)[0]


def run_packed(
    scene: Scene,
    duration: float | None = None,
    on_step: Callable[[int], None] | None = None,
    max_steps: int = MAX_STEPS,
    chunk: int = 0,
) -> tuple[Trajectory, np.ndarray]:
    """:func:`simulate_packed` and the kernel's ``S_*`` counters ``(9,)``."""
    n_steps = step_count(scene, duration, max_steps)
    n_bodies = len(scene.bodies)
    startup = StepLog(scene.timestep)
    overlaps = initial_overlaps(scene) if n_bodies else []
    startup.warn_overlaps(overlaps, stacklevel=3)
    messages = startup.messages
    g = pack_geometry(scene.bodies, scene.static)
    poses = np.zeros((n_steps + 1, n_bodies, 3))
    twists = np.zeros((n_steps + 1, n_bodies, 3))
    poses[0] = np.array([b.pose for b in scene.bodies]).reshape(n_bodies, 3)
    twists[0] = np.array([b.twist for b in scene.bodies]).reshape(n_bodies, 3)
    counts = np.zeros(n_steps, dtype=np.int64)
    penetration = np.zeros(n_steps)
    lifted = np.zeros(n_steps)
    params = _params(scene)
    ci = np.zeros((16, 4), dtype=np.int64)
    cf = np.zeros((16, 7))
    prev_trip = np.zeros((16, 4), dtype=np.int64)
    prev_isl = np.zeros((16, 2), dtype=np.int64)
    prev_count = np.zeros(2, dtype=np.int64)
    stats = np.zeros(9, dtype=np.int64)
    log = np.zeros((MAX_MESSAGES, 5), dtype=np.int64)
    prev_key = np.zeros((16, 4), dtype=np.int64)
    prev_imp = np.zeros((16, 2))
    residuals = np.zeros(n_steps)
    methods = np.zeros(n_steps, dtype=np.int64)
    sensors = scene_sensor_log(scene, n_steps)
    if scene.sensors:  # one step per call: the sensors read each step's contacts and impulses
        chunk = 1
    done = 0
    size = chunk if chunk > 0 else (8 if on_step is not None else n_steps)
    while done < n_steps:
        stop = min(n_steps, done + size)
        t0 = time.perf_counter()
        ci, cf, prev_trip, prev_isl, prev_key, prev_imp = run_kernel(
            g.body_i, g.body_f, g.verts, g.static_i, g.static_f, g.static_verts, params,
            poses, twists, counts, penetration, lifted, done, stop,
            ci, cf, prev_trip, prev_isl, prev_count, stats, log,
            prev_key, prev_imp, residuals, methods,
        )  # fmt: skip
        elapsed = time.perf_counter() - t0
        if scene.sensors:
            k = int(counts[done])
            sensors.record(done, ci[:k, 0], ci[:k, 1], cf[:k, :2], cf[:k, 2:4], prev_imp[:k],
                           poses[done])  # fmt: skip
        if on_step is not None:
            for i in range(done, stop):
                on_step(i)
            if chunk <= 0:
                size = max(1, min(100_000, int(size * 0.25 / max(elapsed, 1e-6))))
        done = stop
    final = detect_contacts_packed(
        scene.bodies, scene.static, poses[-1], np.zeros(n_bodies), scene.contact_distance, g
    )
    deepest = max(0.0, -float(final.phi.min())) if len(final) else 0.0
    messages.extend(_failure_message(row, scene.timestep) for row in log[: int(stats[S_LOGGED])])
    traj = Trajectory(
        names=scene.names,
        times=np.arange(n_steps + 1) * scene.timestep,
        poses=poses,
        twists=twists,
        energy=energy(scene.bodies, scene.gravity, poses, twists),
        contact_counts=counts,
        penetration=penetration,
        steps=n_steps,
        lcp_failures=int(stats[S_FAILURES]),
        max_penetration=max(deepest, float(penetration.max(initial=0.0))),
        max_lcp_size=int(stats[S_MAX_SIZE]),
        messages=tuple(messages[:MAX_MESSAGES]),
        correction_energy=lifted,
        failed_steps=int(stats[S_FAILED_STEPS]),
        initial_overlaps=tuple(overlaps),
        lcp_residuals=residuals,
        lcp_methods=np.array([METHOD_OF_CODE[m].value for m in range(3)])[methods],
        lcp_tolerance=scene.settings.lcp_tolerance,
        sensors=sensors.readings(),
    )
    return traj, stats


def _failure_message(row: np.ndarray, h: float) -> str:
    """The reference step's wording for a failed LCP logged by the kernel."""
    step, n, code, pivots, kind = (int(x) for x in row)
    status = _STATUS[code] if code < len(_STATUS) else "failed"
    why = f"{status}: compiled Lemke's method ({pivots} pivots)"
    if kind == 2:
        return (
            f"t = {(step + 1) * h:.6g} s: NSGS on an island of {n} contacts missed the "
            f"tolerance after {pivots} sweeps ({status}); its last iterate was applied"
        )
    if kind == 0:
        text = f"LCP of {n} unknowns failed ({why}); island stopped"
    else:
        text = f"position-correction LCP of {n} unknowns failed ({why}); island not corrected"
    return f"t = {(step + 1) * h:.6g} s: {text}"


# The names of contactmech 0.1, kept importable (docs/index.md, "Names of compiled code").
simulate_compiled = simulate_packed
run_compiled = run_packed
supports_compiled = is_packable
