"""Report section: touch, state estimation and system identification (the course's
perception block: sensing, filtering, identification)."""

from __future__ import annotations

from importlib import resources

import numpy as np

from contactmech.dynamics.bodies import Body, Shape, StaticGeometry
from contactmech.dynamics.sensors import ForceTorqueSensor, Sensor, TactileSensor
from contactmech.dynamics.simulate import Scene, simulate
from contactmech.estimation import Gaussian, localize_by_touch, sensed_push, track_push
from contactmech.estimation.identify import run_identify
from contactmech.estimation.touch import Touch, probe_contact
from contactmech.files.identify_file import load_identify
from contactmech.pushing.limit_surface import limit_surface, limit_surface_wrench
from contactmech.pushing.pusher_slider import pusher_slider
from contactmech.pushing.support import box_support
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["estimation_section"]

_EXAMPLES = ("friction", "limit_surface", "inertia", "articulation")


def _identify_all() -> dict[str, tuple]:
    out = {}
    for name in _EXAMPLES:
        path = resources.files("contactmech") / "examples" / f"identify_{name}.yaml"
        with resources.as_file(path) as p:
            problem = load_identify(p)
            out[name] = (problem, *run_identify(problem))
    return out


def _touch_run() -> tuple[float, float, float, int]:
    """Six probes of a triangle at a pose drawn from the prior: errors (m, deg), min ESS."""
    tri = np.array([[-0.04, -0.03], [0.06, -0.03], [-0.04, 0.05]])
    std = np.array([0.02, 0.02, np.radians(15.0)])
    rng = np.random.default_rng(0)
    truth = std * rng.normal(size=3)
    touches = []
    for angle in np.radians([0.0, 100.0, 200.0, 290.0, 45.0, 160.0]):
        d = -np.array([np.cos(angle), np.sin(angle)])
        start = -0.2 * d + rng.uniform(-0.01, 0.01, 2)
        contact = probe_contact(tri, truth, start, d)
        noise = 5e-4 * rng.normal(size=2)
        if contact is not None:
            touches.append(Touch(start, d, contact + noise))
    res = localize_by_touch(tri, touches, np.zeros(3), std)
    err = float(np.linalg.norm(res.pose[:2] - truth[:2]))
    return err, float(np.degrees(abs(res.pose[2] - truth[2]))), float(res.ess.min()), len(touches)


def _sensed_slide(ctx: ReportContext) -> float:
    """A box sliding to rest with a force/torque sensor (1 % noise) and a tactile sole: the
    figure, and the friction ratio ``-f_x / f_y`` its sensor reads while it slides."""
    import matplotlib.pyplot as plt

    from contactmech.viz.sensors import plot_sensor_readings

    box = Body("box", Shape.box(0.2, 0.1), mass=1.0, position=[0, 0.05], velocity=[1.0, 0.0],
               mu=0.4)  # fmt: skip
    sole = TactileSensor("sole", "box", taxels=8, spacing=0.025, origin=[0, -0.05])
    sensors: list[Sensor] = [ForceTorqueSensor("ft", "box", noise=[0.1, 0.002]), sole]
    floor = StaticGeometry.halfplane([0, 0], [0, 1], mu=0.4)
    run = simulate(Scene([box], [floor], timestep=0.001, duration=0.4, sensors=sensors))
    fig = plot_sensor_readings(run.times, sensors, run.sensors, title="a box sliding to rest")
    fig.savefig(ctx.out / "estimation_sensors.png", dpi=100)
    plt.close(fig)
    sliding = run.twists[1:, 0, 0] > 1e-6
    ft = run.sensors["ft"][sliding]
    return float(-ft[:, 0].mean() / ft[:, 1].mean())


def estimation_section(ctx: ReportContext) -> Section:
    """Track a sensed push, identify the shipped logs, localise by touch."""
    import matplotlib.pyplot as plt

    from contactmech.viz.identification import plot_identification
    from contactmech.viz.tracking import plot_tracked_push

    box = box_support(0.09, 0.09)
    model = pusher_slider(limit_surface(box, 0.35, 10.33), box, "left", 0.3)
    dt, steps = 0.01, 400
    t = np.arange(steps) * dt
    controls = np.column_stack([np.full(steps, 0.05), 0.02 * np.sin(1.5 * t)])
    push = sensed_push(model, controls, dt, [0.0, 0.0, 0.0, 0.01], dropout=(2.0, 3.0))
    sigma = np.array([0.002, 0.002, 0.035])
    init = Gaussian(np.r_[push.vision[0], 0.0], np.diag(np.r_[sigma**2, 0.02**2]))
    track = track_push(model, controls, dt, push.vision, push.forces, initial=init,
                       vision_sigma=sigma, force_sigma=0.02 * model.ls.f_max)  # fmt: skip
    seen = np.all(np.isfinite(push.vision), axis=1)
    raw = float(np.sqrt(np.mean(np.sum((push.vision[seen, :2] - push.states[seen, :2]) ** 2, 1))))
    err = np.linalg.norm(track.means[:, :2] - push.states[:, :2], axis=1)
    rmse, drop_max = float(np.sqrt(np.mean(err**2))), float(err[push.dropout].max())
    fig = plot_tracked_push(push.times, push.states, push.vision, track.means,
                            track.covariances, push.dropout, title="tracked push")  # fmt: skip
    fig.savefig(ctx.out / "estimation_track.png", dpi=100)
    plt.close(fig)

    slide_ratio = _sensed_slide(ctx)
    runs = _identify_all()
    problem, ls_fit, ls_out = runs["limit_surface"]
    fig = plot_identification("limit_surface", problem.log, ls_fit, "identify_limit_surface.yaml")
    truth = limit_surface(box_support(0.1, 0.1), 0.4, 5.0, "exact")
    turn = np.linspace(0.0, 2 * np.pi, 181)
    for ax, plane in zip(fig.axes, ((1.0, 1.0, 0.0), (1.0, 0.0, 1.0)), strict=True):
        # by the square's symmetry these twist planes map onto the wrench slices drawn
        v = np.column_stack([np.cos(turn) * plane[0], np.sin(turn) * plane[1],
                             np.sin(turn) * plane[2] / truth.c])  # fmt: skip
        w = np.array([limit_surface_wrench(truth, x) for x in v])
        ax.plot(w[:, 0], w[:, 2] if plane[2] else w[:, 1], "k--", lw=1, label="exact surface")
        ax.legend(fontsize=8)
    fig.savefig(ctx.out / "estimation_limit_surface.png", dpi=100)
    plt.close(fig)
    problem, inertia, inertia_out = runs["inertia"]
    fig = plot_identification("inertia", problem.log, inertia, "identify_inertia.yaml")
    fig.savefig(ctx.out / "estimation_inertia.png", dpi=100)
    plt.close(fig)

    mu = runs["friction"][2]
    art = runs["articulation"][2]
    axis_err = float(np.degrees(np.arccos(min(1.0, abs(art["axis"][2])))))
    touch_mm, touch_deg, touch_ess, n_touch = _touch_run()
    ratio = ls_out["tau_max"] / (0.4 * 5.0 * 0.1)
    numbers = {
        "track_rmse": rmse, "vision_rmse": raw, "dropout_max_error": drop_max,
        "track_nis": track.residual, "mu": mu["mu"], "mu_std_error": mu["std_error"],
        "poly4_tau_ratio": ratio, "inertia_consistent": inertia_out["min_eigenvalue"] >= -1e-9,
        "articulation": art["kind"].value, "articulation_axis_error_deg": axis_err,
        "sensed_friction_ratio": slide_ratio,
        "touch_error_m": touch_mm, "touch_error_deg": touch_deg, "touch_min_ess": touch_ess,
    }  # fmt: skip
    paragraphs = (
        "The simulator's sensors read each step's contact impulses over the step: a box "
        "sliding to rest on a floor of μ = 0.4 feels the floor's force, whose ratio −f_x/f_y "
        f"its force/torque sensor (1 % noise) reads as {slide_ratio:.3f} while it slides; the "
        "tactile row under its sole carries the weight on the front cells, where friction "
        "tilts it, until the box sticks.",
        "The pushing tracker is an extended Kalman filter on the pusher-slider model (Hogan & "
        "Rodriguez 2016) corrected by vision (33 Hz, σ = 2 mm, 2°) and by the pusher's "
        "force/torque sensor, whose reading is the ellipsoidal limit surface's wrench of the "
        f"predicted twist. Over a {steps * dt:g} s push with 3 % actuation noise its position "
        f"error is {1000 * rmse:.2g} mm RMS against {1000 * raw:.2g} mm for vision alone; "
        f"through the 1 s vision dropout (red) it stays within {1000 * drop_max:.2g} mm, and "
        f"its normalised innovations average {track.residual:.2f} per component (1 when "
        "consistent).",
        "Identification from the shipped logs, each made by our own models with known truth: "
        f"the pusher's μ = {mu['mu']:.4f} ± {mu['std_error']:.1g} (truth 0.3) from the sliding "
        "pushes, which sit on the motion cone's edges; the convex quartic limit surface of "
        f"Zhou et al. (2018) fitted to 120 pushes of a square gives τ_max/(μ f_n a) = "
        f"{ratio:.4f} (exact 0.3826), beside the exact surface (dashed); a two-link arm's "
        "base inertial parameters by least squares (3-s.e. bars) and under the pseudo-inertia "
        "LMIs (Wensing et al. 2017); a door handle's track is revolute with its axis "
        f"{axis_err:.2g}° from vertical.",
        f"By touch alone, {n_touch} probes of a triangle at an unknown pose localise it to "
        f"{1000 * touch_mm:.2g} mm and {touch_deg:.2g}° with the particle filter on the "
        f"contact manifold (Koval et al. 2015); its effective sample size never drops below "
        f"{touch_ess:.0%} of the particles.",
    )
    return Section(
        key="estimation",
        title="Touch, state estimation and system identification",
        notes="course outline, perception: tactile and force sensing, state estimation, "
        "system identification",
        paragraphs=paragraphs,
        figures=(
            Figure("estimation_sensors.png", "force/torque and tactile readings of a slide"),
            Figure("estimation_track.png", "tracked push with 2σ covariance ellipses"),
            Figure("estimation_limit_surface.png", "identified quartic vs the exact surface"),
            Figure("estimation_inertia.png", "the arm's base parameters with error bars"),
        ),
        tables=(
            Table(
                ("check", "value", "target"),
                (
                    ("F/T friction ratio while sliding", f"{slide_ratio:.3f}", "μ = 0.4"),
                    ("tracker RMSE / vision RMSE", f"{rmse / raw:.2f}", "≤ 0.5"),
                    ("error through a 1 s dropout", f"{1000 * drop_max:.2g} mm", "< 5 mm"),
                    ("pusher μ", f"{mu['mu']:.4f} ± {mu['std_error']:.1g}", "0.3"),
                    ("quartic τ_max / (μ f_n a)", f"{ratio:.4f}", "0.3826 ± 1 %"),
                    ("door axis error", f"{axis_err:.2g}°", "< 1°"),
                    (
                        "touch localisation",
                        f"{1000 * touch_mm:.2g} mm, {touch_deg:.2g}°",
                        "< 3 mm, < 3°",
                    ),
                ),
                "Numbers of this run",
            ),
        ),
        numbers=numbers,
    )
