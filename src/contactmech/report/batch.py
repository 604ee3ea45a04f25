"""Report section: batched force closure of random grasps (notes §2.2.3;
:mod:`contactmech.grasp.batch`)."""

from __future__ import annotations

import math
import time

import numpy as np

from contactmech.grasp.batch import force_closure_batch
from contactmech.grasp.objects import DiskObject
from contactmech.report.page import Figure, ReportContext, Section, Table

__all__ = ["BATCH", "MUS", "batch_section"]

#: Grasps per friction coefficient and contact count.
BATCH = 20_000
#: Friction coefficients swept.
MUS = tuple(np.round(np.linspace(0.0, 1.0, 11), 2).tolist())


def batch_section(ctx: ReportContext) -> Section:
    """Fraction of random disk grasps in force closure against μ, and the throughput."""
    from contactmech.viz.grasp_batch import plot_closure_fractions

    rng = np.random.default_rng(2024)
    disk = DiskObject(np.zeros(2), 1.0)  # contacts uniform on the unit circle, normals inward
    samples = {n: disk.sample_boundary(BATCH * n, rng) for n in (2, 3)}
    grasps = {n: (p.reshape(BATCH, n, 2), d.reshape(BATCH, n, 2)) for n, (p, d) in samples.items()}
    start = time.perf_counter()
    force_closure_batch(grasps[2][0][:4], grasps[2][1][:4], 0.5, progress=False)
    warmup = time.perf_counter() - start  # compiling or loading the kernels
    fractions: dict[int, list[float]] = {2: [], 3: []}
    elapsed = 0.0
    for n, (points, normals) in grasps.items():
        for mu in MUS:
            start = time.perf_counter()
            result = force_closure_batch(points, normals, mu, progress=False)
            elapsed += time.perf_counter() - start
            fractions[n].append(float(result.closed.mean()))
    total = 2 * len(MUS) * BATCH
    rate = total / elapsed
    closed_form = [2.0 * math.atan(mu) / math.pi for mu in MUS]
    worst = max(abs(a - b) for a, b in zip(fractions[2], closed_form))
    sigma3 = 3 * 0.5 / math.sqrt(BATCH)
    fig = plot_closure_fractions(list(MUS), fractions, closed_form, BATCH)
    fig.savefig(ctx.out / "grasp_batch_fraction.png", dpi=100)
    rows = tuple(
        (f"{mu:.1f}", f"{f2:.4f}", f"{c:.4f}", f"{f3:.4f}")
        for mu, f2, c, f3 in zip(MUS, fractions[2], closed_form, fractions[3])
    )
    paragraphs = (
        f"force_closure_batch decides many grasps through one compiled kernel with the "
        f"verdicts of force_closure. Here {BATCH:,} random grasps of two and of three contacts "
        f"on a unit disk (normals to the centre) are decided for each of {len(MUS)} friction "
        f"coefficients: {total:,} grasps in {elapsed:.2f} s, {rate:,.0f} grasps per second "
        f"on this machine (first call, compiling or loading the kernels: {warmup:.2f} s).",
        "Two contacts close the disk exactly when the chord between them lies inside both "
        "friction cones, i.e. it deviates from a diameter by less than 2 atan μ; with "
        "uniform angles that happens with probability 2 atan(μ) / π. The measured fractions "
        f"follow it within {worst:.4f}, {'inside' if worst < sigma3 else 'outside'} three "
        f"standard deviations of the sampling error (3 · 0.5 / √{BATCH:,} = {sigma3:.4f}). "
        "Three contacts close more often; neither closes without friction, since every "
        "normal passes through the centre and no normal force makes a torque.",
    )
    return Section(
        key="batch",
        title="Batched grasp analysis",
        notes="§2.2.3 Grasp Analysis - Force Closure (LP2), for many grasps at once",
        paragraphs=paragraphs,
        figures=(Figure("grasp_batch_fraction.png", "fraction of random grasps in force closure"),),
        tables=(
            Table(
                ("μ", "2 contacts", "2 atan(μ)/π", "3 contacts"),
                rows,
                f"Fraction of {BATCH:,} random grasps in force closure, this run",
            ),
        ),
        numbers={
            "batch": BATCH,
            "mus": list(MUS),
            "fractions": {str(n): f for n, f in fractions.items()},
            "closed_form_two_contacts": closed_form,
            "grasps_per_second": rate,
            "warmup_seconds": warmup,
            "largest_deviation_two_contacts": worst,
        },
    )
