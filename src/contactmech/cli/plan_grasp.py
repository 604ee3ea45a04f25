"""``contactmech plan-grasp OBJECT``: sample, filter and rank grasps of a grasp object.

``OBJECT`` is a grasp-object file (:mod:`contactmech.files.object_file`) or a mesh file
(STL, OBJ, PLY; a mesh that is not watertight gives a one-line warning on stderr). The grasps are
sampled with a seeded generator (``--seed``), so the same command prints the same bytes.

``--robust`` re-ranks by robust quality (:mod:`contactmech.grasp.robust`): the best
``ROBUST_POOL * top`` grasps of the nominal ranking are each scored on ``--robust-samples``
perturbed copies (``--sigma-position``, default 2 % of the grasp's length; ``--sigma-normal``
0.05 rad; ``--sigma-mu`` 0.05; drawn with ``--seed``) and ranked by the lower ``--quantile``
(0.05) of ``--metric``; ``--json`` gains ``"robust": {"mean", "quantile", "q", "samples",
...}`` per grasp.

``--metric learned:MODEL`` ranks the force-closure grasps by a model of ``contactmech
learn-grasp`` (:func:`contactmech.grasp.learned.rank_learned`: its predicted probability of
robust force closure, the ``learned`` quality of each grasp); a joblib model is a pickle:
load only models you trust. It does not combine with ``--robust``.

``--simulate`` tries the ``--simulate-top K`` (default 3) best grasps in the 3-D step
(:mod:`contactmech.dynamics.grasp_lift`): free fingers at the contacts, force
controlled, squeeze the object (``--object-mass``, default 0.1 kg) with ``--squeeze`` N
(default twice the least that holds) and lift it at 2 m/s² for 0.25 s. The text gains a
table of the lifts (rank, quality, held, lift, slip, status); ``--json`` gains a
``"simulation"`` object per simulated grasp (``status``, ``success``, ``message``, ``held``,
``lift``, ``hand_lift``, ``slip``, ``squeeze``, ``steps``, ``residual``, ``slip_tolerance``).
A grasp of an object the 3-D step cannot take (a planar object, a non-convex mesh) gets the
status ``unsupported``.
"""

from __future__ import annotations

import argparse
import math
import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any

from contactmech.cli._common import (
    add_strict,
    check_outputs,
    dump_json,
    ensure_parent,
    exit_status,
    flag_names,
    use_agg_backend,
    warn_user,
)
from contactmech.errors import InputError
from contactmech.files.object_file import GraspPlanProblem, load_object
from contactmech.grasp.robust import (
    DEFAULT_ROBUST_SAMPLES,
    DEFAULT_SIGMA_MU,
    DEFAULT_SIGMA_NORMAL,
    ROBUST_POOL,
    RobustQuality,
    rank_robust,
)
from contactmech.grasp.synthesis import (
    GRIPPERS,
    METRICS,
    GraspPlan,
    check_grasp_sizes,
    plan_grasps,
)
from contactmech.validation import nonnegative_float, positive_float

if TYPE_CHECKING:
    from contactmech.dynamics.grasp_lift import LiftResult

__all__ = [
    "ANIMATES",
    "COMMAND",
    "SIMULATE_TOP",
    "add_robust_arguments",
    "add_simulate_arguments",
    "format_lifts",
    "format_plan",
    "format_result",
    "register",
    "robust_settings",
    "run",
    "simulate_settings",
    "solve",
    "to_json",
    "write_animation",
    "write_plot",
]

#: The command name (the module's name has an underscore).
COMMAND = "plan-grasp"

#: ``--animate`` is refused (a grasp does not move).
ANIMATES = False


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        COMMAND,
        help="sample grasps of an object, keep those in force closure, rank them",
        description="Sample parallel-jaw or point-contact grasps of a grasp object (YAML: "
        "polygon, box or disk; or a solid box, sphere or cylinder), keep those in force "
        "closure and rank them by a quality "
        "metric.",
    )
    parser.add_argument("object", metavar="OBJECT", help="grasp-object file (.yaml or .json)")
    parser.add_argument("--gripper", choices=GRIPPERS, default="parallel-jaw")
    parser.add_argument(
        "--contacts",
        type=int,
        default=None,
        help="contacts per grasp (points gripper; default 3, at most 16)",
    )
    parser.add_argument("--mu", type=float, default=0.5, help="finger friction (default 0.5)")
    parser.add_argument(
        "--max-width", type=float, default=None, help="parallel-jaw opening (default: no limit)"
    )
    parser.add_argument(
        "--metric",
        type=_metric,
        default="ferrari_canny",
        help=f"{', '.join(METRICS)} or learned:MODEL (a learn-grasp model; default ferrari_canny)",
    )
    parser.add_argument("--top", type=int, default=5, help="grasps to keep (default 5)")
    parser.add_argument(
        "--samples", type=int, default=1000, help="grasps sampled (default 1000, at most 100,000)"
    )
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--json", action="store_true", help="print the plan as JSON")
    parser.add_argument("--plot", metavar="FILE", help="draw the best grasps into FILE (PNG)")
    add_strict(parser, "no sampled grasp is in force closure (success false)")
    add_robust_arguments(parser, "rank by the robust lower quantile of --metric")
    add_simulate_arguments(parser)
    parser.set_defaults(run=run)


#: Grasps ``--simulate`` lifts unless ``--simulate-top`` says otherwise.
SIMULATE_TOP = 3


def add_simulate_arguments(parser: Any) -> None:
    """``--simulate`` and its settings."""
    parser.add_argument(
        "--simulate", action="store_true", help="lift the best grasps in the 3-D simulator"
    )
    parser.add_argument(
        "--simulate-top",
        metavar="K",
        type=int,
        default=None,
        help=f"grasps to lift, best first (default {SIMULATE_TOP})",
    )
    parser.add_argument(
        "--object-mass", metavar="KG", type=float, default=None, help="default 0.1 kg"
    )
    parser.add_argument(
        "--squeeze",
        metavar="N",
        type=float,
        default=None,
        help="mean normal squeeze (default: twice the least that holds)",
    )


def simulate_settings(args: argparse.Namespace) -> dict[str, Any] | None:
    """The lift's keyword arguments from the flags (``None`` without ``--simulate``); a lift
    flag without ``--simulate``, or a bad value, is an error naming the flag."""
    given = {
        "--simulate-top": args.simulate_top,
        "--object-mass": args.object_mass,
        "--squeeze": args.squeeze,
    }
    if not args.simulate:
        for flag, value in given.items():
            if value is not None:
                raise InputError(flag, value, "needs --simulate")
        return None
    top = SIMULATE_TOP if args.simulate_top is None else args.simulate_top
    if top < 1:
        raise InputError("--simulate-top", top, "must be >= 1")
    settings: dict[str, Any] = {"top": top}
    with flag_names("object_mass", "squeeze"):
        if args.object_mass is not None:
            settings["mass"] = positive_float(args.object_mass, "object_mass")
        if args.squeeze is not None:
            settings["squeeze"] = nonnegative_float(args.squeeze, "squeeze")
    return settings


def add_robust_arguments(parser: Any, what: str) -> None:
    """``--robust`` and its settings (shared with ``contactmech grasp``)."""
    parser.add_argument("--robust", action="store_true", help=f"{what} (perturbed samples)")
    parser.add_argument(
        "--robust-samples",
        metavar="N",
        type=int,
        default=DEFAULT_ROBUST_SAMPLES,
        help=f"perturbed copies per grasp (default {DEFAULT_ROBUST_SAMPLES})",
    )
    parser.add_argument(
        "--sigma-position",
        metavar="S",
        type=float,
        default=None,
        help="std of each point coordinate (default: 2%% of the grasp's length)",
    )
    parser.add_argument(
        "--sigma-normal",
        metavar="RAD",
        type=float,
        default=DEFAULT_SIGMA_NORMAL,
        help=f"std (rad) of the normals' rotation (default {DEFAULT_SIGMA_NORMAL:g})",
    )
    parser.add_argument(
        "--sigma-mu",
        metavar="S",
        type=float,
        default=DEFAULT_SIGMA_MU,
        help=f"std of each mu, clipped at 0 (default {DEFAULT_SIGMA_MU:g})",
    )
    parser.add_argument(
        "--quantile",
        metavar="Q",
        type=float,
        default=0.05,
        help="level of the lower quantile (default 0.05)",
    )


def robust_settings(args: argparse.Namespace, seed: int) -> dict[str, Any]:
    """The keyword arguments of :func:`~contactmech.grasp.robust.robust_quality` from the
    flags; a robust flag without ``--robust`` is an error."""
    given = {
        "--robust-samples": args.robust_samples != DEFAULT_ROBUST_SAMPLES,
        "--sigma-position": args.sigma_position is not None,
        "--sigma-normal": args.sigma_normal != DEFAULT_SIGMA_NORMAL,
        "--sigma-mu": args.sigma_mu != DEFAULT_SIGMA_MU,
        "--quantile": args.quantile != 0.05,
    }
    if not args.robust:
        for flag, changed in given.items():
            if changed:
                raise InputError(flag, getattr(args, flag[2:].replace("-", "_")), "needs --robust")
    return {
        "samples": args.robust_samples,
        "sigma_position": args.sigma_position,
        "sigma_normal": args.sigma_normal,
        "sigma_mu": args.sigma_mu,
        "quantile": args.quantile,
        "seed": seed,
    }


#: The prefix of a learned metric, ``learned:MODEL``.
LEARNED = "learned:"


def _metric(text: str) -> str:
    if text in METRICS or (text.startswith(LEARNED) and len(text) > len(LEARNED)):
        return text
    raise argparse.ArgumentTypeError(
        f"invalid choice: {text!r} (choose from {', '.join(METRICS)} or learned:MODEL)"
    )


def run(args: argparse.Namespace) -> int:
    learned = None
    if args.metric.startswith(LEARNED):
        if args.robust:
            raise InputError("--robust", True, "does not combine with a learned metric")
        from contactmech.grasp.learned import load_grasp_model

        learned = load_grasp_model(args.metric[len(LEARNED) :])
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", UserWarning)
        obj = load_object(args.object)
    for w in caught:  # e.g. a mesh that is not watertight: one line each
        warn_user(COMMAND, str(w.message))
    if args.gripper == "parallel-jaw":
        if args.contacts not in (None, 2):
            raise InputError("--contacts", args.contacts, "a parallel-jaw gripper has 2")
        contacts = 2
    else:
        contacts = 3 if args.contacts is None else args.contacts
    settings = robust_settings(args, args.seed)
    lifting = simulate_settings(args)
    check_outputs(args.plot)
    with flag_names("samples", "contacts"):
        check_grasp_sizes(args.samples, contacts, obj.dim)
    plan = plan_grasps(
        obj,
        gripper=args.gripper,
        contacts=contacts,
        mu=args.mu,
        max_width=args.max_width,
        metric="ferrari_canny" if learned is not None else args.metric,
        top=_pool(args, learned is not None),
        samples=args.samples,
        seed=args.seed,
    )
    if learned is not None:
        from contactmech.grasp.learned import rank_learned

        plan = rank_learned(plan, learned, args.top, args.metric)
    robust: tuple[RobustQuality, ...] | None = None
    doc = None
    if args.robust:
        ranked = rank_robust(plan, args.top, **settings)
        plan, robust = ranked.plan, ranked.robust
        doc = ranked.to_dict()
    lifts = None
    if lifting is not None:
        from contactmech.dynamics.grasp_lift import simulate_plan

        lifts = simulate_plan(plan, **lifting)
    if args.json:
        doc = plan.to_dict() if doc is None else doc
        for row, lifted in zip(doc["grasps"], lifts or ()):
            row["simulation"] = lifted.to_dict()
        dump_json(doc)
    else:
        print(format_plan(plan, robust))
        if lifts is not None:
            print(format_lifts(plan, lifts))
    if args.plot:
        use_agg_backend()
        from contactmech.viz.synthesis import plot_grasp_plan

        path = ensure_parent(args.plot)
        plot_grasp_plan(plan, show=args.top).savefig(path, dpi=110)
        if not args.json:
            print(f"wrote {path}")
    return exit_status(args, plan.success)


def _pool(args: argparse.Namespace, learned: bool) -> int:
    """How many grasps the sampling plan keeps for a re-ranking (all for a learned one)."""
    if learned and args.top > 0:
        return max(args.samples, args.top)
    return ROBUST_POOL * args.top if args.robust and args.top > 0 else args.top


def solve(problem: GraspPlanProblem) -> GraspPlan:
    """The ``contactmech plan`` handler's solver: :func:`plan_grasps` with the default settings
    of ``contactmech plan-grasp`` (parallel jaw, mu 0.5, 1000 samples, seed 0, top 5)."""
    return plan_grasps(problem.object)


def format_result(problem: GraspPlanProblem, plan: GraspPlan) -> str:
    """The ``contactmech plan`` handler's text: :func:`format_plan`."""
    return format_plan(plan)


def to_json(problem: GraspPlanProblem, plan: GraspPlan) -> dict[str, Any]:
    """The ``contactmech plan --json`` fields: ``plan-grasp --json``'s, with ``status``
    ``solved`` (some grasp is in force closure) or ``not_found``, ``objective`` the best
    grasp's quality by the ranking metric, and no poses, forces, wrenches or inputs."""
    best = plan.grasps[0].quality[plan.metric] if plan.grasps else None
    found = bool(plan.grasps)
    return {
        **plan.to_dict(),
        "status": "solved" if found else "not_found",
        "success": found,
        "message": f"{len(plan.grasps)} grasp(s) in force closure, best first"
        if found
        else "no sampled grasp is in force closure",
        "objective": best,
        "solve_time": None,
        **dict.fromkeys(("poses", "forces", "wrenches", "inputs")),
    }


def write_plot(problem: GraspPlanProblem, plan: GraspPlan, path: Path) -> Path:
    """Draw the best grasps into ``path`` (a PNG)."""
    use_agg_backend()
    import matplotlib.pyplot as plt

    from contactmech.viz.synthesis import plot_grasp_plan

    target = ensure_parent(path)
    fig = plot_grasp_plan(plan, show=len(plan.grasps))
    fig.savefig(target, dpi=110)
    plt.close(fig)
    return target


def write_animation(problem: GraspPlanProblem, plan: GraspPlan | None, path: Path) -> Path:
    """Refused: a grasp does not move (one line on stderr, exit status 2)."""
    raise InputError("--animate", str(path), "a grasp does not move: draw it with --plot")


def format_lifts(plan: GraspPlan, lifts: tuple[LiftResult, ...]) -> str:
    """One row per lifted grasp: rank, the ranking metric, held, lift and slip (mm), squeeze
    (N) and status; a header line says the finger model."""
    lines = [
        "lift (3-D step, exact cone; force-controlled fingers):",
        f"rank  {plan.metric:<13}  held  lift (mm)  slip (mm)  squeeze (N)  status",
    ]
    for g, r in zip(plan.grasps, lifts):
        cells = "  ".join(
            "-".ljust(w) if not math.isfinite(x) else f"{x:<{w}.4g}"
            for x, w in ((1e3 * r.lift, 9), (1e3 * r.slip, 9), (r.squeeze, 11))
        )
        lines.append(
            f"{g.rank:<4}  {g.quality[plan.metric]:<13.4g}  {'yes' if r.held else 'no':<4}  "
            f"{cells}  {r.status.value}"
        )
    if not lifts:
        lines.append("no grasp to lift")
    return "\n".join(lines)


def format_plan(plan: GraspPlan, robust: tuple[RobustQuality, ...] | None = None) -> str:
    """A header line of counts, then one row per grasp (rank, metrics, width, points); with
    ``robust``, the robust mean and lower quantile of the ranking metric too."""
    lines = [
        f"{plan.object.name}: {plan.gripper}, mu = {plan.mu:g}: {plan.sampled} sampled, "
        f"{plan.candidates} candidates, {plan.closed} in force closure; ranked by {plan.metric}"
    ]
    if not plan.grasps:
        lines.append("no grasp in force closure")
        return "\n".join(lines)
    extra = ""
    if robust:
        r0 = robust[0]
        lines[0] += (
            f" (robust: {r0.samples} samples, sigma_position {r0.sigma_position:.3g}, "
            f"sigma_normal {r0.sigma_normal:g}, sigma_mu {r0.sigma_mu:g})"
        )
        extra = f"robust mean  q{r0.q:g}".ljust(22) + "  "
    learned = "learned" in plan.grasps[0].quality
    if learned:
        extra = "learned   " + extra
    lines.append(f"rank  ferrari_canny  min_singular  d_star    {extra}width     points")
    for k, g in enumerate(plan.grasps):
        q = g.quality
        pts = " ".join("(" + ", ".join(f"{x:.4g}" for x in p) + ")" for p in g.points)
        cells = f"{q['learned']:<8.4g}  " if learned else ""
        if robust:
            cells += f"{robust[k].mean:<11.4g}  {robust[k].quantile:<8.4g}".ljust(22) + "  "
        lines.append(
            f"{g.rank:<4}  {q['ferrari_canny']:<13.4g}  {q['min_singular']:<12.4g}  "
            f"{q['d_star']:<8.4g}  {cells}{g.width:<8.4g}  {pts}"
        )
    return "\n".join(lines)
