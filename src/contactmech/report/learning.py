"""Report section: learning on the simulators (:mod:`contactmech.envs`) and the learned grasp
quality (:mod:`contactmech.grasp.learned`).

Gymnasium and scikit-learn come with the ``envs`` extra: without them (a plain ``pip install
.``) the section says how to install them instead of failing the demo.
"""

from __future__ import annotations

import importlib.util
from importlib import resources
from typing import Any

import numpy as np

from contactmech.files.object_file import load_object
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["envs_available", "learning_section"]

KEY = "learning"
TITLE = "Learning on the simulators"
NOTES = "course outline, learning block: Gymnasium environments, experts, learned grasp quality"
#: The shipped objects of the learned-quality run, and the one held out.
OBJECTS = ("box", "l_shape", "cylinder")
HELD_OUT = "l_shape"


def envs_available() -> bool:
    """Whether Gymnasium and scikit-learn (the ``envs`` extra) can be imported."""
    return all(importlib.util.find_spec(m) is not None for m in ("gymnasium", "sklearn"))


def _episodes() -> tuple[dict[str, dict[str, float]], list[Any]]:
    import gymnasium as gym

    import contactmech.envs as envs

    runs: dict[str, dict[str, float]] = {}
    frames = []
    for name, expert_of, count, baseline in (
        ("PlanarGrasp-v0", envs.PlanarGraspExpert, 10, True),
        ("PushToPose-v0", envs.PushToPoseExpert, 1, True),
        ("ArmPush-v0", envs.ArmPushExpert, 1, False),  # a random episode runs 3 s: 1,500 steps
    ):
        env = gym.make(f"contactmech/{name}", render_mode="rgb_array")
        expert = envs.evaluate(env, expert_of(env), count, seed=0)
        frames.append(env.render())
        runs[name] = {
            "episodes": count,
            "expert_success": expert.success_rate,
            "expert_mean_length": float(np.mean(expert.lengths)),
        }
        if baseline:
            random = envs.evaluate(env, envs.RandomPolicy(env.action_space, 0), count, seed=0)
            runs[name]["random_success"] = random.success_rate
    return runs, frames


def _learned() -> dict[str, Any]:
    from contactmech.grasp.dataset import grasp_dataset
    from contactmech.grasp.learned import table_arrays, train_grasp_model

    folder = resources.files("contactmech") / "examples"
    objects = []
    for name in OBJECTS:
        with resources.as_file(folder / f"object_{name}.yaml") as path:
            objects.append(load_object(path))
    table = grasp_dataset(
        objects,
        grasps_per_object=40,
        seed=1,
        max_width=0.09,
        scheduler="synchronous",
        progress=False,
    )
    result = train_grasp_model(table_arrays(table), [HELD_OUT])
    return result.to_dict()


def learning_section(ctx: ReportContext) -> Section:
    """The environments' experts against random policies, a frame of each, and the learned
    grasp quality on a held-out shipped object."""
    if not envs_available():
        text = (
            "This section runs Gymnasium environments and scikit-learn, which come with the "
            "envs extra: pip install 'contactmech[envs]' (or '.[envs]' from a clone), then "
            "run contactmech demo again."
        )
        return Section(KEY, TITLE, NOTES, (text,), numbers={"skipped": "needs contactmech[envs]"})
    import matplotlib.pyplot as plt

    runs, frames = _episodes()
    learned = _learned()
    fig, axes = plt.subplots(1, 3, figsize=(12, 4))
    for ax, frame, name in zip(axes, frames, runs, strict=True):
        ax.imshow(frame)
        ax.set_title(f"contactmech/{name} (expert)", fontsize=9)
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(ctx.out / "learning.png", dpi=90)
    plt.close(fig)
    rows = tuple(
        (
            f"contactmech/{name}",
            str(int(r["episodes"])),
            f"{r['expert_success']:.0%}",
            f"{r['random_success']:.0%}" if "random_success" in r else "not run",
        )
        for name, r in runs.items()
    )
    auc = learned["roc_auc"]
    fc = learned["ferrari_canny_auc"]
    paragraphs = (
        "Three Gymnasium environments on the library's models, each with an expert from the "
        "library: PlanarGrasp-v0 (one parallel-jaw grasp on a random polygon, rewarded by the "
        "robust Ferrari-Canny quality; the analytic planner), PushToPose-v0 (the "
        "pusher-slider on its limit surface; the family-of-modes MPC) and ArmPush-v0 (a "
        "two-link arm in the Stewart-Trinkle simulator pushing a box to a goal; a task-space "
        "push controller). The table gives this run's success rates on seeded episodes (no random "
        "ArmPush episode: one runs its whole 3 s, 1,500 simulator steps).",
        f"A learned grasp quality (learn-grasp): a classifier of robust force closure from "
        f"six local-geometry features, trained on grasps of the shipped "
        f"{', '.join(o for o in OBJECTS if o != HELD_OUT)} objects and tested on the "
        f"{HELD_OUT}: held-out ROC AUC {auc:.3f} against {fc:.3f} for the nominal "
        f"Ferrari-Canny ε, accuracy {learned['accuracy']:.3f} against "
        f"{learned['majority_accuracy']:.3f} for always guessing the common label.",
    )
    return Section(
        key=KEY,
        title=TITLE,
        notes=NOTES,
        paragraphs=paragraphs,
        figures=(Figure("learning.png", "a frame of each environment after its expert"),),
        tables=(
            Table(
                ("environment", "episodes", "expert success", "random success"),
                rows,
                "Numbers of this run",
            ),
        ),
        numbers={"environments": runs, "learned_grasp": learned},
    )
