"""Report section: grasp quality metrics (course outline, part 1: grasp analysis and synthesis;
Ferrari and Canny, ICRA 1992)."""

from __future__ import annotations

import math

import numpy as np

from contactmech.contact import Contact
from contactmech.grasp import Grasp
from contactmech.grasp.quality import ferrari_canny, grasp_quality
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["quality_section"]

#: Friction coefficients of the ε(μ) curve.
_MUS = np.linspace(0.05, 1.5, 30)


def _disk_grasp(n: int, mu: float) -> Grasp:
    """``n`` equally spaced hard contacts on the unit circle, normals into the disk."""
    angles = 2.0 * np.pi * np.arange(n) / n
    points = np.column_stack([np.cos(angles), np.sin(angles)])
    return Grasp(tuple(Contact(p, -p, mu=mu) for p in points), name=f"disk-{n}")


def _square_grasp() -> Grasp:
    """Four frictionless fingers on the square [-1, 1]², offset by h = 0.5 from the axes."""
    offsets = [(1.0, 0.5, -1.0, 0.0), (-1.0, -0.5, 1.0, 0.0), (0.5, 1.0, 0.0, -1.0)]
    offsets.append((-0.5, -1.0, 0.0, 1.0))
    return Grasp(
        tuple(Contact(np.array([x, y]), np.array([nx, ny])) for x, y, nx, ny in offsets),
        name="square-4",
    )


def quality_section(ctx: ReportContext) -> Section:
    """Ferrari-Canny ε against two closed forms, and ε(μ) of a three-finger disk grasp."""
    import matplotlib.pyplot as plt

    square = ferrari_canny(_square_grasp(), torque_scale=1.0)
    h = 0.5
    square_closed = h / math.sqrt(1.0 + 4.0 * h * h)
    l1 = [ferrari_canny(_disk_grasp(3, mu), torque_scale=1.0).epsilon for mu in _MUS]
    linf = [ferrari_canny(_disk_grasp(3, mu), torque_scale=1.0, norm="Linf").epsilon for mu in _MUS]
    bound = 1.0 / math.tan(math.pi / 3)  # ε = μ exactly up to μ = cot(π/N)
    below = _MUS <= bound
    disk_error = float(np.max(np.abs(np.asarray(l1)[below] - _MUS[below])))
    metrics = grasp_quality(_disk_grasp(3, 0.3), torque_scale=1.0)

    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    ax.plot(_MUS, l1, "o-", ms=3, label="ε, L1 (total normal force ≤ 1)")
    ax.plot(_MUS, linf, "s-", ms=3, label="ε, L∞ (each normal force ≤ 1)")
    ax.plot(_MUS[below], _MUS[below], "k--", lw=1, label="closed form ε = μ (μ ≤ cot 60°)")
    ax.axvline(bound, color="0.6", lw=0.8)
    ax.set_xlabel("friction coefficient μ")
    ax.set_ylabel("Ferrari-Canny ε (λ = 1)")
    ax.set_title("three hard fingers on a unit disk")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(ctx.out / "quality_disk.png", dpi=100)
    plt.close(fig)

    numbers = {
        "square_epsilon": square.epsilon,
        "square_closed_form": square_closed,
        "disk_epsilon_error_below_cot": disk_error,
        "disk_mu_0.3": metrics.to_dict(),
    }
    paragraphs = (
        "The Ferrari-Canny quality ε is the radius of the largest ball about the origin inside "
        "the grasp wrench space: the convex hull of the contacts' primitive wrenches (L1: the "
        "fingers share a unit total normal force) or their Minkowski sum (L∞: each finger "
        "pushes up to 1). Torques are multiplied by λ, here 1; ε = 0 unless the grasp is in "
        "force closure. Where d* of the closure LP is a margin of one program, ε is a metric "
        "comparable across grasps with the same λ.",
        "Four frictionless fingers on the square [−1, 1]², each offset h = 0.5 from an axis, "
        f"give ε = {square.epsilon:.12g}; the closed form h/√(1 + 4h²) is "
        f"{square_closed:.12g}. Three equally spaced hard fingers on a unit disk have ε = μ as "
        f"long as μ ≤ cot(π/3) = {bound:.4f} (this run: largest deviation {disk_error:.1e}); "
        "beyond it the hull's side facets come closer than μ and ε grows more slowly, as the "
        "curve shows. The L∞ set contains the L1 set, so its ε is never smaller.",
    )
    return Section(
        key="quality",
        title="Grasp quality metrics",
        notes="course outline, part 1: grasp analysis and synthesis (Ferrari and Canny 1992)",
        paragraphs=paragraphs,
        figures=(Figure("quality_disk.png", "ε against μ, L1 and L∞, with the closed form"),),
        tables=(
            Table(
                ("metric (disk, 3 fingers, μ = 0.3, λ = 1)", "value"),
                (
                    ("Ferrari-Canny ε (L1)", f"{metrics.epsilon:.6g}"),
                    ("smallest singular value of G", f"{metrics.min_singular_value:.6g}"),
                    ("isotropy σ_min / σ_max", f"{metrics.isotropy:.6g}"),
                    ("wrench ellipsoid volume", f"{metrics.wrench_ellipsoid_volume:.6g}"),
                    ("d* of LP2 (notes §2.2.3)", f"{metrics.d_star:.6g}"),
                ),
                "Numbers of this run",
            ),
        ),
        numbers=numbers,
    )
