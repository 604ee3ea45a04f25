"""``contactmech simulate SCENE [--json] [--csv FILE] [--plot FILE.png] [--animate FILE.gif]``.

Runs a scene file (see :mod:`contactmech.files.scene_file`) with Stewart–Trinkle time
stepping, with a progress bar on a terminal. Prints a table of the final states (or, with
``--json``, ``time``, ``steps``, ``lcp_failures``, ``max_penetration``, ``bodies`` and more);
``--explain T`` shows the contacts, modes and impulses of the step at time ``T`` (in 3-D
too: the friction impulse's two components along the contact tangents);
``--csv`` writes one row per step ``t, <name>.x, <name>.y, <name>.theta, <name>.vx,
<name>.vy, <name>.omega`` (then each arm's and sensor's columns); ``--plot`` draws the paths
with body snapshots; ``--animate`` writes a GIF. A bad scene is one line on stderr and exit
status 2.

Scenes with robot arms: the table adds each arm's final joint state; ``--json``
adds ``robots: {name: {joint_angles, joint_velocities, end_effector, contact_force}}`` (and
``modes``, ``switch_times`` for an arm driven by a mode schedule) where
``contact_force`` *summarises* the per-step force on the end-effector link (``final`` and
``max`` ``[f_x, f_y]`` of largest magnitude, N; ``steps_in_contact``); ``--csv`` adds
``<arm>.q<j>`` and ``<arm>.qd<j>`` columns; ``--plot`` draws the arm snapshots, the
end-effector path, joint angles and contact force against time
(:func:`contactmech.viz.robots.plot_robot_panels`); ``--animate`` draws the links.
``--explain`` names links ``<arm>.link<i>``.

Scenes with ``sensors`` (:mod:`contactmech.dynamics.sensors`): ``--json`` adds ``sensors:
{name: {type, target, frame, columns, final, mean, min, max}}``; ``--csv`` adds
``<sensor>.fx, <sensor>.fy, <sensor>.tau`` (force/torque, N and N m) and ``<sensor>.p1 ..
<sensor>.p<n>`` (tactile, N per cell), the reading over the step that ends at the row's time
(``nan`` at ``t = 0``).

``--sweep SWEEP.yaml --out RESULTS.parquet [--workers N | --scheduler ADDRESS]`` runs the
scene once per run of the sweep file (:mod:`contactmech.dynamics.sweep`) on Dask and writes
one Parquet row per run (:mod:`contactmech.dynamics.sweep_run`); progress on stderr.

Runs longer than :data:`PROGRESS_AFTER` seconds show a progress bar (stderr, terminals only).
More than ``--max-steps`` steps (default 10^6) are refused before the run, naming the count.
Warnings (one line each on stderr): bodies overlapping at ``t = 0`` (names and depth), and at
the end of the run the number of LCP failures, if any, and each failed run check
(:mod:`contactmech.dynamics.run_checks`: a state that diverged, an arm driven deeper than half
a link radius into a contact, a kinematic body off its path); ``--json`` has the run's
``status`` (``solved``, ``lcp_failed``, ``diverged``, ``penetrated``, ``off_path``),
``success`` and ``message``; ``--strict`` exits with status 1 when the run is not a success,
as it does when a step's recorded residual (``lcp.max_residual`` of ``--json``, with
``lcp.tolerance``, ``lcp.steps_over_tolerance`` and the steps each method answered,
``lcp.methods``) exceeds the scene's ``lcp_tolerance``. The output paths are checked before
the run.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from contactmech.cli._common import (
    Progress,
    check_outputs,
    dump_json,
    ensure_parent,
    use_agg_backend,
    warn_user,
)
from contactmech.dynamics.explain import explain_step
from contactmech.dynamics.sensors import Sensor, sensor_columns
from contactmech.dynamics.simulate import (
    MAX_STEPS,
    OverlapWarning,
    Scene,
    Trajectory,
    simulate,
    step_count,
)
from contactmech.dynamics.spatial_simulate import SpatialScene
from contactmech.dynamics.summary import (  # re-exported: they live in the library
    format_final_states,
    robot_summary,
    summary,
)
from contactmech.errors import InputError
from contactmech.files.scene_file import load_scene
from contactmech.validation import nonnegative_float

__all__ = [
    "csv_header",
    "format_explanation",
    "format_final_states",
    "register",
    "robot_summary",
    "run",
    "summary",
    "write_csv",
]

_FIELDS = ("x", "y", "theta", "vx", "vy", "omega")
#: The columns per body of a 3-D run: position, quaternion, velocity, angular velocity.
_FIELDS_3D = ("x", "y", "z", "qw", "qx", "qy", "qz", "vx", "vy", "vz", "wx", "wy", "wz")

#: The progress bar appears once a run has taken this long (s).
PROGRESS_AFTER = 1.5


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "simulate",
        help="simulate a planar scene of rigid bodies with contact and friction",
        description="Simulate SCENE (YAML/JSON) with Stewart-Trinkle time stepping.",
    )
    parser.add_argument("scene", help="scene file (.yaml, .yml or .json)")
    parser.add_argument(
        "--duration", type=float, default=None, help="override the scene's duration (s)"
    )
    parser.add_argument("--json", action="store_true", help="print a JSON summary")
    parser.add_argument("--csv", metavar="FILE", help="write the states, one row per step")
    parser.add_argument("--plot", metavar="FILE.png", help="plot paths and body snapshots")
    parser.add_argument("--animate", metavar="FILE.gif", help="write an animated GIF")
    parser.add_argument(
        "--max-steps",
        type=int,
        default=MAX_STEPS,
        metavar="N",
        help=f"refuse runs of more than N steps (default {MAX_STEPS:,})",
    )
    parser.add_argument(
        "--strict",
        action="store_true",
        help="exit with status 1 if the run failed (an LCP failure, a divergence, a deep "
        "penetration, a kinematic body off its path) or an LCP missed the tolerance",
    )
    parser.add_argument(
        "--sweep",
        metavar="SWEEP.yaml",
        help="run the scene once per run of this sweep file on Dask (needs --out)",
    )
    parser.add_argument(
        "--out", metavar="RESULTS.parquet", help="with --sweep: the Parquet table of the runs"
    )
    parser.add_argument(
        "--workers", type=int, default=None, metavar="N", help="with --sweep: local workers"
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        default=None,
        help="with --sweep: a running Dask scheduler (tcp://host:8786) or 'synchronous'",
    )
    parser.add_argument(
        "--explain",
        metavar="T",
        type=float,
        default=None,
        help="also show the contacts, modes and impulses of the step at time T (s)",
    )
    parser.set_defaults(run=run)


def csv_header(
    names: tuple[str, ...], joints: dict[str, int] | None = None, dimension: int = 2
) -> list[str]:
    """``t`` then ``<name>.x, <name>.y, <name>.theta, <name>.vx, <name>.vy, <name>.omega``
    (in 3-D ``<name>.x, .y, .z, .qw, .qx, .qy, .qz, .vx, .vy, .vz, .wx, .wy, .wz``), then per
    arm (``joints``: name -> joint count) ``<arm>.q1 ..`` and ``<arm>.qd1 ..``."""
    fields = _FIELDS_3D if dimension == 3 else _FIELDS
    arms = [
        f"{arm}.{kind}{j + 1}"
        for arm, n in (joints or {}).items()
        for kind in ("q", "qd")
        for j in range(n)
    ]
    return ["t"] + [f"{name}.{f}" for name in names for f in fields] + arms


def write_csv(traj: Trajectory, path: str | Path, sensors: Sequence[Sensor] = ()) -> Path:
    """Write one row per sample (``t = 0`` and after every step), then the columns of
    ``sensors`` (:func:`~contactmech.dynamics.sensors.sensor_columns`): row ``i + 1`` holds
    the reading over step ``i`` (the step that ends at that sample), row 0 ``nan``."""
    p = ensure_parent(path)
    states = np.concatenate([traj.poses, traj.twists], axis=2)  # (T, B, 6) or (T, B, 13)
    arms = [a for rt in traj.robots.values() for a in (rt.q, rt.qd)]
    readings = [np.vstack([np.full((1, s.width), np.nan), traj.sensors[s.name]]) for s in sensors]
    table = np.column_stack([traj.times, states.reshape(len(traj.times), -1), *arms, *readings])
    joints = {name: rt.q.shape[1] for name, rt in traj.robots.items()}
    dimension = 3 if traj.poses.shape[-1] == 7 else 2
    columns = [c for s in sensors for c in sensor_columns(s)]
    header = ",".join(csv_header(traj.names, joints, dimension) + columns)
    np.savetxt(p, table, delimiter=",", header=header, comments="", fmt="%.12g")
    return p


def format_explanation(rows: list[dict[str, Any]]) -> str:
    """A text table of :func:`explain_step` rows (in 3-D the friction impulse's two
    components along ``(t1, t2)``)."""
    if not rows:
        return "no contacts: free flight (v+ = v + h M^-1 f_e)"
    wide = len(rows[0]["point"]) == 3
    lines = [
        f"{'a':<10} {'b':<10} {'point (m)':>{30 if wide else 20}} "
        f"{'normal':>{23 if wide else 16}} {'phi (m)':>10} "
        f"{'mode':<10} {'c_n (N s)':>10} {'c_t (N s)':>{21 if wide else 10}}"
    ]
    for r in rows:
        point = "(" + ", ".join(f"{x:.4f}" for x in r["point"]) + ")"
        normal = "(" + ", ".join(f"{x:.3f}" for x in r["normal"]) + ")"
        ft = r["friction_impulse"]
        friction = f"{ft[0]:>10.5f} {ft[1]:>10.5f}" if wide else f"{ft:>10.5f}"
        lines.append(
            f"{r['a']:<10} {r['b']:<10} {point:>{30 if wide else 20}} "
            f"{normal:>{23 if wide else 16}} {r['phi']:>10.2e} "
            f"{r['mode']:<10} {r['normal_impulse']:>10.5f} {friction}"
        )
    return "\n".join(lines)


class _LateProgress:
    """A :class:`Progress` bar that appears only once a run has taken :data:`PROGRESS_AFTER`
    seconds (short runs print nothing; the bar itself shows only on a terminal)."""

    def __init__(self, total: int) -> None:
        self.total = total
        self.count = 0
        self.start = time.monotonic()
        self.bar: Progress | None = None

    def update(self, _i: int) -> None:
        self.count += 1
        if self.bar is not None:
            self.bar.update()
        elif self.count % 64 == 0 and time.monotonic() - self.start > PROGRESS_AFTER:
            # stderr passed explicitly: Progress's default is bound when _common is imported
            label = f"simulate {self.total:,} steps"
            self.bar = Progress(self.total, label, stream=sys.stderr)
            self.bar.update(self.count)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.__exit__()


def _run_scene(
    scene: Scene | SpatialScene, duration: float | None, max_steps: int = MAX_STEPS
) -> Trajectory:
    total = scene.duration if duration is None else nonnegative_float(duration, "--duration")
    progress = _LateProgress(step_count(scene, total, max_steps))
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", OverlapWarning)
            traj = simulate(scene, total, on_step=progress.update, max_steps=max_steps)
    finally:
        progress.close()
    for w in caught:
        if issubclass(w.category, OverlapWarning):
            _warn(str(w.message))
        else:  # not ours: hand it back to the warnings machinery
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    if traj.lcp_failures:
        first = traj.failure_messages[0] if traj.failure_messages else ""
        _warn(
            f"the LCP failed {traj.lcp_failures} times on {traj.failed_steps} of "
            f"{traj.steps} steps (each failed island was stopped for its step); first: {first}"
        )
    for _, message in traj.verdicts:
        _warn(message)
    return traj


def _warn(message: str) -> None:
    warn_user("simulate", message)


def run_sweep(args: argparse.Namespace, scene: Scene | SpatialScene) -> int:
    """``--sweep``: :func:`~contactmech.dynamics.sweep_run.simulate_many` into ``--out``;
    prints the runs, errors and LCP failures (``--json``: as a mapping). ``--strict``:
    exit 1 when a run failed or one of its steps missed the tolerance."""
    for option in ("csv", "plot", "animate", "explain", "duration"):
        if getattr(args, option) is not None:
            raise InputError(f"--{option}", getattr(args, option), "cannot go with --sweep")
    if args.out is None or Path(args.out).suffix.lower() != ".parquet":
        raise InputError("--out", args.out, "--sweep needs --out RESULTS.parquet")
    if args.workers is not None and args.scheduler is not None:
        raise InputError("--workers", args.workers, "cannot go with --scheduler")
    from contactmech.dynamics.sweep_run import simulate_many
    from contactmech.files.sweep_file import load_sweep

    spec = load_sweep(args.sweep)
    table = simulate_many(scene, spec, args.workers, args.scheduler, out=ensure_parent(args.out))
    status = table.column("status").to_pylist()
    report = {
        "runs": table.num_rows,
        "ok": status.count("ok"),
        "lcp_failed": status.count("lcp_failed"),
        "errors": status.count("error"),
        "out": str(args.out),
    }
    if args.json:
        dump_json(report)
    else:
        print(
            f"{report['runs']} runs: {report['ok']} ok, {report['lcp_failed']} with LCP "
            f"failures, {report['errors']} errors -> {args.out}"
        )
    return 1 if args.strict and report["ok"] < report["runs"] else 0


def run(args: argparse.Namespace) -> int:
    for option, suffix in (("plot", ".png"), ("animate", ".gif")):
        target = getattr(args, option)
        if target is not None and Path(target).suffix.lower() != suffix:
            raise InputError(f"--{option}", target, f"must end with {suffix}")
    if args.max_steps < 1:
        raise InputError("--max-steps", args.max_steps, "must be >= 1")
    scene = load_scene(args.scene)
    if args.sweep is not None:
        return run_sweep(args, scene)
    for option in ("out", "workers", "scheduler"):
        if getattr(args, option) is not None:
            raise InputError(f"--{option}", getattr(args, option), "needs --sweep")
    check_outputs(args.csv, args.plot, args.animate)
    traj = _run_scene(scene, args.duration, args.max_steps)
    if args.csv:
        write_csv(traj, args.csv, scene.sensors if isinstance(scene, Scene) else ())
    if isinstance(scene, SpatialScene):
        return _finish_spatial(args, scene, traj)
    if args.plot or args.animate:
        use_agg_backend()
        from contactmech.viz.animate import animate_scene
        from contactmech.viz.robots import plot_robot_panels
        from contactmech.viz.trajectory_panels import plot_trajectory_panels

        if args.plot:
            title = Path(args.scene).name
            plot = plot_robot_panels if scene.robots else plot_trajectory_panels
            plot(scene, traj, ensure_parent(args.plot), title=title)
        if args.animate:
            animate_scene(scene, traj, ensure_parent(args.animate))
    report = summary(scene, traj)
    arms = [(rt.q, rt.qd, rt.tau) for rt in traj.robots.values()]
    return _report(args, scene, traj, report, arms)


def _report(
    args: argparse.Namespace,
    scene: Scene | SpatialScene,
    traj: Trajectory,
    report: dict[str, Any],
    arms: list[tuple[np.ndarray, np.ndarray, np.ndarray]],
) -> int:
    """``--explain`` (the step at the chosen time, :func:`explain_step`), then the summary
    as JSON or the final states as text, and the exit status; ``arms`` each arm's ``(q,
    q_d, tau)`` over the run."""
    rows = None
    if args.explain is not None:
        if not (np.isfinite(args.explain) and 0 <= args.explain <= traj.times[-1]):
            raise InputError("--explain", args.explain, "must be a time within the run")
        i = min(round(args.explain / scene.timestep), traj.steps)
        states = [
            (q[i], qd[i], tau[i] if i < traj.steps else np.zeros(q.shape[1])) for q, qd, tau in arms
        ]
        time = float(traj.times[i])
        rows = explain_step(scene, traj.poses[i], traj.twists[i], states or None, time)
        report["explain"] = {"time": time, "contacts": rows}
    if args.json:
        dump_json(report)
    else:
        print(format_final_states(traj))
        if rows is not None:
            print(f"\nStep at t = {traj.times[i]:.6g} s:")
            print(format_explanation(rows))
    return 1 if args.strict and (not traj.success or traj.steps_over_tolerance) else 0


def _finish_spatial(args: argparse.Namespace, scene: SpatialScene, traj: Trajectory) -> int:
    """Figures, summary, ``--explain`` and exit status of a 3-D run."""
    if args.plot or args.animate:
        use_agg_backend()
        from contactmech.viz.spatial import animate_spatial, plot_spatial_panels

        if args.plot:
            plot_spatial_panels(scene, traj, ensure_parent(args.plot), title=Path(args.scene).name)
        if args.animate:
            animate_spatial(scene, traj, ensure_parent(args.animate))
    report = summary(scene, traj)
    report["dimension"] = 3
    return _report(args, scene, traj, report, [])
