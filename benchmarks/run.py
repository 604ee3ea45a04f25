"""One runner for every benchmark: ``python -m benchmarks [--quick] [--only GROUP] [--out FILE]``.

It imports every ``benchmarks/bench_*.py`` module, collects its ``workloads(quick)`` (and its
``fidelity(quick)`` checks, if any), runs them one after the other and prints two tables:
speed (workload, contactmech, peer, ratio, target, whether the answers agree) and fidelity
(one column per engine). Both are written as Markdown, with the machine and the date, to
``--out`` (default ``benchmarks/RESULTS.md``).

Nothing stops the run: a module without ``workloads`` is skipped with a note, a peer that is
not installed (:class:`~benchmarks.workload.PeerMissing`) leaves its columns empty with a
note, and a workload that raises becomes an error row. The exit status is 1 when any row is
an error, else 0.
"""

from __future__ import annotations

import argparse
import datetime
import importlib
import importlib.metadata
import math
import os
import pkgutil
import platform
import subprocess
import sys
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType

HERE = Path(__file__).resolve().parent
if __package__ in (None, ""):  # run as a script: python benchmarks/run.py
    sys.path.insert(0, str(HERE.parent))
    if (HERE.parent / "src" / "contactmech").is_dir():
        sys.path.insert(1, str(HERE.parent / "src"))

from benchmarks.workload import (  # noqa: E402
    FidelityCheck,
    Measurement,
    PeerMissing,
    Workload,
    speed_ratio,
)

__all__ = ["Report", "SpeedRow", "collect", "discover", "machine", "main", "run"]

#: Distributions whose versions RESULTS.md records (peer name -> distribution).
PEERS = {
    "quantecon": "quantecon",
    "pymunk": "pymunk",
    "mujoco": "mujoco",
    "pybullet": "pybullet",
    "drake": "drake",
    "clarabel": "clarabel",
}


@dataclass(frozen=True)
class SpeedRow:
    """One printed row of the speed table (cells already formatted)."""

    group: str
    workload: str
    contactmech: str
    peer: str
    peer_value: str
    ratio: str
    target: str
    agree: str
    error: bool = False


@dataclass
class Report:
    """Everything one run produced."""

    speed: list[SpeedRow] = field(default_factory=list)
    #: ``(scenario, engine, metrics)``; metrics is a status text when the engine did not run.
    fidelity: list[tuple[str, str, dict[str, float] | str]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def errors(self) -> int:
        return sum(r.error for r in self.speed) + sum(
            isinstance(m, str) and m.startswith("error") for _, _, m in self.fidelity
        )


def discover(only: str | None = None) -> tuple[list[ModuleType], list[str], list[SpeedRow]]:
    """Import the ``bench_*`` modules (only ``bench_<only>`` when it exists).

    Returns the modules, notes, and error rows for modules that fail to import.
    """
    names = sorted(m.name for m in pkgutil.iter_modules([str(HERE)]) if m.name.startswith("bench_"))
    if only is not None and f"bench_{only}" in names:
        names = [f"bench_{only}"]
    modules, notes, errors = [], [], []
    for name in names:
        try:
            modules.append(importlib.import_module(f"benchmarks.{name}"))
        except Exception as exc:
            notes.append(f"`{name}`: import failed ({_brief(exc)})")
            errors.append(_error_row(name, f"{name} (import)", exc))
    return modules, notes, errors


def collect(
    modules: Sequence[ModuleType], quick: bool, only: str | None = None
) -> tuple[list[Workload], list[FidelityCheck], list[str], list[SpeedRow]]:
    """Every module's workloads and fidelity checks, filtered by ``only`` (a group, or the
    module's name without ``bench_``); notes and error rows for modules that cannot give them.
    """
    workloads: list[Workload] = []
    checks: list[FidelityCheck] = []
    notes: list[str] = []
    errors: list[SpeedRow] = []
    for module in modules:
        short = module.__name__.rsplit(".", 1)[-1]
        whole = only is None or short == f"bench_{only}"
        if not callable(getattr(module, "workloads", None)):
            notes.append(f"`{short}`: no `workloads(quick)` yet, skipped")
            continue
        try:
            workloads += [w for w in module.workloads(quick) if whole or w.group == only]
            if callable(getattr(module, "fidelity", None)):
                checks += [c for c in module.fidelity(quick) if whole or c.group == only]
        except Exception as exc:
            notes.append(f"`{short}`: building its workloads failed ({_brief(exc)})")
            errors.append(_error_row(short, f"{short} (workloads)", exc))
    return workloads, checks, notes, errors


def run(
    workloads: Sequence[Workload],
    checks: Sequence[FidelityCheck] = (),
    progress: Callable[[str], None] | None = None,
) -> Report:
    """Run every workload and check; never raises for a failing workload or a missing peer."""
    report = Report()
    for w in workloads:
        if progress:
            progress(w.name)
        report.speed.append(_run_workload(w, report.notes))
    for c in checks:
        if progress:
            progress(f"{c.scenario} ({c.engine})")
        metrics: dict[str, float] | str
        try:
            metrics = {k: float(v) for k, v in c.measure().items()}
        except PeerMissing as exc:
            _note(report.notes, f"{c.engine} skipped: {exc}")
            metrics = "not installed"
        except Exception as exc:
            report.notes.append(f"{c.engine} on '{c.scenario}' raised {_brief(exc)}")
            metrics = f"error: {type(exc).__name__}"
        report.fidelity.append((c.scenario, c.engine, metrics))
    return report


def _run_workload(w: Workload, notes: list[str]) -> SpeedRow:
    try:
        ours: Measurement = w.ours()
    except Exception as exc:
        notes.append(f"'{w.name}' raised {_brief(exc)}")
        return _error_row(w.group, w.name, exc, w.peer_name)
    peer_value = ratio = agree = ""
    met: bool | None = None
    if w.peer is not None:
        try:
            theirs = w.peer()
        except PeerMissing as exc:
            _note(notes, f"{w.peer_name or 'peer'} skipped: {exc}")
            peer_value = "not installed"
        except Exception as exc:
            notes.append(f"'{w.name}': peer {w.peer_name} raised {_brief(exc)}")
            peer_value = f"error: {type(exc).__name__}"
        else:
            peer_value = _value(theirs.value, w.unit)
            r = speed_ratio(ours.value, theirs.value, w.higher_is_better)
            ratio = f"{r:.3g}×"
            met = None if w.target is None else r >= w.target
            if w.agree is not None:
                try:
                    agree = "yes" if w.agree(ours.answer, theirs.answer) else "NO"
                except Exception as exc:
                    agree = f"error: {type(exc).__name__}"
    target = "" if w.target is None else f"≥ {w.target:g}×"
    if met is not None:
        target += " met" if met else " not met"
    if w.note:
        _note(notes, w.note)
    return SpeedRow(
        w.group,
        w.name,
        _value(ours.value, w.unit),
        w.peer_name,
        peer_value,
        ratio,
        target,
        agree,
        error=peer_value.startswith("error") or agree.startswith("error"),
    )


def _note(notes: list[str], text: str) -> None:
    if text not in notes:
        notes.append(text)


def _error_row(group: str, name: str, exc: BaseException, peer: str = "") -> SpeedRow:
    return SpeedRow(group, name, f"error: {_brief(exc)}", peer, "", "", "", "", error=True)


def _brief(exc: BaseException) -> str:
    frame = traceback.extract_tb(exc.__traceback__)[-1:] if exc.__traceback__ else []
    where = f" at {Path(frame[0].filename).name}:{frame[0].lineno}" if frame else ""
    text = f"{type(exc).__name__}: {exc}"
    return (text[:160] + "...") if len(text) > 160 else text + where


def _value(value: float, unit: str) -> str:
    if not math.isfinite(value):
        return f"{value} {unit}"
    text = f"{value:,.0f}" if abs(value) >= 1000 else f"{value:.3g}"
    return f"{text} {unit}"


def _sci(value: float) -> str:
    return "0" if value == 0 else f"{value:.2g}"


def machine() -> dict[str, str]:
    """CPU model, cores, OS, Python, numerical libraries and every peer's version."""
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    info = {
        "CPU": cpu,
        "cores": str(os.cpu_count()),
        "OS": platform.platform(),
        "Python": platform.python_version(),
    }
    if hasattr(os, "getloadavg"):
        info["load average (1, 5, 15 min) at the end"] = ", ".join(
            f"{x:.2f}" for x in os.getloadavg()
        )
    for dist in ("contactmech", "numpy", "scipy", "numba"):
        info[dist] = _version(dist)
    commit = _git_commit()
    if commit:
        info["contactmech"] += f" (commit {commit})"
    for name, dist in PEERS.items():
        info[name] = _version(dist)
    return info


def _version(dist: str) -> str:
    """The imported module's ``__version__`` for contactmech (the tree being measured), the
    installed distribution's version for the others."""
    if dist != "contactmech":
        try:
            return importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            return "not installed"
    try:
        return str(importlib.import_module(dist).__version__)
    except (ImportError, AttributeError):
        return "not installed"


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(
            ["git", *args], cwd=HERE, capture_output=True, text=True, timeout=5, check=False
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def _git_commit() -> str:
    """The short commit of the tree measured, marked when it has uncommitted changes."""
    commit = _git("rev-parse", "--short", "HEAD")
    if not commit:
        return ""
    return commit + (" + uncommitted changes" if _git("status", "--porcelain", "-uno") else "")


SPEED_HEADER = ["workload", "contactmech", "peer", "peer, same run", "ratio", "target", "agree"]


def tables(report: Report) -> tuple[list[list[str]], list[list[str]]]:
    """The speed and fidelity tables as rows of cells (first row: header)."""
    speed = [SPEED_HEADER] + [
        [r.workload, r.contactmech, r.peer, r.peer_value, r.ratio, r.target, r.agree]
        for r in report.speed
    ]
    engines = list(dict.fromkeys(e for _, e, _ in report.fidelity))
    scenarios = list(dict.fromkeys(s for s, _, _ in report.fidelity))
    fidelity = [["scenario", "metric", *engines]]
    for scenario in scenarios:
        results = {e: m for s, e, m in report.fidelity if s == scenario}
        names = [k for m in results.values() if isinstance(m, dict) for k in m]
        for metric in dict.fromkeys(names) or ["(none ran)"]:
            row = [scenario, metric]
            for e in engines:
                m = results.get(e, "")
                row.append(_sci(m[metric]) if isinstance(m, dict) and metric in m else str(m))
            fidelity.append(row)
    return speed, fidelity


def text_table(rows: list[list[str]]) -> str:
    """Columns padded to their widest cell."""
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip() for r in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def markdown_table(rows: list[list[str]]) -> str:
    """A GitHub Markdown table (``|`` in cells escaped)."""
    esc = [[c.replace("|", "\\|") for c in r] for r in rows]
    lines = ["| " + " | ".join(r) + " |" for r in esc]
    lines.insert(1, "|" + "|".join("---" for _ in rows[0]) + "|")
    return "\n".join(lines)


def markdown(report: Report, info: dict[str, str], command: str, when: str) -> str:
    """The whole RESULTS.md."""
    speed, fidelity = tables(report)
    parts = [
        "# Benchmark results",
        "",
        f"Written by `{command}` on {when}. Figures depend on the machine and its load; every",
        "ratio is contactmech's speed over the peer's, measured in the same run (> 1: contactmech",
        "is faster). Re-measure with the command above; see `benchmarks/README.md`.",
        "",
        "## Machine",
        "",
        markdown_table([["item", "value"], *([k, v] for k, v in info.items())]),
        "",
        "## Speed",
        "",
        markdown_table(speed) if len(speed) > 1 else "(no workloads ran)",
        "",
    ]
    if len(fidelity) > 1:
        parts += [
            "## Fidelity (same scenes, same run)",
            "",
            "Creep: distance moved along an incline where static friction must hold the box;",
            "drift: largest sideways motion of a box of a resting stack; sink: largest drop.",
            "",
            markdown_table(fidelity),
            "",
        ]
    if report.notes:
        parts += ["## Notes", "", *(f"- {n}" for n in report.notes), ""]
    return "\n".join(parts)


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: see the module docstring."""
    parser = argparse.ArgumentParser(
        prog="python -m benchmarks",
        description="Run every benchmark side by side with its peers; write the results.",
    )
    parser.add_argument("--quick", action="store_true", help="small sizes and short runs")
    parser.add_argument(
        "--only", metavar="GROUP", help="one group (e.g. simulate, lcp, grasp, fidelity)"
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=HERE / "RESULTS.md",
        metavar="FILE",
        help="Markdown file to write (default: benchmarks/RESULTS.md)",
    )
    args = parser.parse_args(argv)
    modules, notes, import_errors = discover(args.only)
    workloads, checks, more_notes, build_errors = collect(modules, args.quick, args.only)
    if not workloads and not checks:
        notes.append(f"no workload in group {args.only!r}" if args.only else "no workload found")
    report = run(workloads, checks, progress=lambda s: print(f"... {s}", file=sys.stderr))
    report.speed[:0] = import_errors + build_errors
    report.notes[:0] = notes + more_notes
    if args.quick:
        report.notes.insert(0, "quick mode: smaller sizes and shorter runs than the full run")
    speed, fidelity = tables(report)
    for table in (speed, fidelity):
        if len(table) > 1:
            print(text_table(table), end="\n\n")
    for note in report.notes:
        print(f"note: {note}")
    when = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    command = "python -m benchmarks" + "".join(
        f" {a}" for a in (argv if argv is not None else sys.argv[1:])
    )
    args.out.write_text(markdown(report, machine(), command, when), encoding="utf-8")
    print(f"wrote {args.out}")
    return 1 if report.errors else 0


if __name__ == "__main__":
    sys.exit(main())
