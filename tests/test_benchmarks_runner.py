"""The benchmark runner (``python -m benchmarks``) on fake workloads: discovery, missing peers,
failing workloads, ratios and the Markdown it writes. Nothing here is timed."""

from __future__ import annotations

import sys
import types
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the repository root

from benchmarks import run as runner
from benchmarks.workload import (
    FidelityCheck,
    Measurement,
    PeerMissing,
    Workload,
)


def fixed(value: float, answer: object = None):
    return lambda: Measurement(value, answer)


def missing() -> Measurement:
    raise PeerMissing("fakepeer not installed")


def broken() -> Measurement:
    raise ValueError("boom")


def module(name: str, **attrs: object) -> types.ModuleType:
    mod = types.ModuleType(f"benchmarks.{name}")
    mod.__dict__.update(attrs)
    return mod


def test_module_without_workloads_is_skipped_with_a_note() -> None:
    good = module("bench_good", workloads=lambda quick: [Workload("g", "w", "us", fixed(1.0))])
    bad = module("bench_bad", workloads=lambda quick: 1 / 0)
    workloads, checks, notes, errors = runner.collect([module("bench_old"), good, bad], quick=True)
    assert [w.name for w in workloads] == ["w"] and checks == []
    assert any("bench_old" in n and "skipped" in n for n in notes)
    assert [e.workload for e in errors] == ["bench_bad (workloads)"] and errors[0].error


def test_only_filters_by_group_or_module_name() -> None:
    rows = [Workload("a", "wa", "us", fixed(1.0)), Workload("b", "wb", "us", fixed(1.0))]
    mods = [module("bench_x", workloads=lambda quick: rows)]
    assert [w.name for w in runner.collect(mods, True, only="b")[0]] == ["wb"]
    assert len(runner.collect(mods, True, only="x")[0]) == 2


def test_failing_workload_is_an_error_row_and_the_run_goes_on() -> None:
    report = runner.run(
        [Workload("g", "first", "us", broken), Workload("g", "second", "us", fixed(2.0))]
    )
    first, second = report.speed
    assert first.error and first.contactmech.startswith("error: ValueError: boom")
    assert not second.error and second.contactmech == "2 us"
    assert report.errors == 1


def test_missing_peer_is_a_note_not_an_error() -> None:
    w = Workload("g", "w", "us", fixed(2.0), "fakepeer", missing, target=1.0)
    report = runner.run([w])
    row = report.speed[0]
    assert row.peer_value == "not installed" and row.ratio == "" and not row.error
    assert report.errors == 0 and any("fakepeer not installed" in n for n in report.notes)


@pytest.mark.parametrize(
    "ours, peer, higher, ratio, target",
    [
        (2.0, 8.0, False, "4×", "≥ 1× met"),  # times: peer takes 4x longer
        (2.0, 8.0, True, "0.25×", "≥ 1× not met"),  # rates: peer does 4x more steps/s
    ],
)
def test_ratio_is_our_speed_over_the_peers(ours, peer, higher, ratio, target) -> None:
    w = Workload("g", "w", "u", fixed(ours), "p", fixed(peer), higher, target=1.0)
    row = runner.run([w]).speed[0]
    assert (row.ratio, row.target) == (ratio, target)


def test_agreement_column() -> None:
    same = lambda a, b: a == b  # noqa: E731
    rows = runner.run(
        [
            Workload("g", "yes", "u", fixed(1.0, 3), "p", fixed(1.0, 3), agree=same),
            Workload("g", "no", "u", fixed(1.0, 3), "p", fixed(1.0, 4), agree=same),
            Workload("g", "n/a", "u", fixed(1.0, 3), "p", fixed(1.0, 4)),
        ]
    ).speed
    assert [r.agree for r in rows] == ["yes", "NO", ""]


def test_fidelity_table_has_a_column_per_engine_and_fills_missing_ones() -> None:
    checks = [
        FidelityCheck("incline", "ours", lambda: {"creep [m]": 0.0, "sink [m]": 1e-19}),
        FidelityCheck("incline", "other", lambda: {"creep [m]": 2.5e-3, "sink [m]": 1e-6}),
        FidelityCheck("incline", "absent", lambda: {"creep [m]": float(missing().value)}),
    ]
    report = runner.run([], checks)
    _, fidelity = runner.tables(report)
    assert fidelity == [
        ["scenario", "metric", "ours", "other", "absent"],
        ["incline", "creep [m]", "0", "0.0025", "not installed"],
        ["incline", "sink [m]", "1e-19", "1e-06", "not installed"],
    ]
    assert report.errors == 0


def test_main_writes_markdown_with_the_machine(monkeypatch, tmp_path) -> None:
    mods = [
        module(
            "bench_fake",
            workloads=lambda quick: [Workload("g", "w", "us/call", fixed(5.0), "p", missing)],
            fidelity=lambda quick: [FidelityCheck("s", "e", lambda: {"m": 1.0})],
        )
    ]
    monkeypatch.setattr(runner, "discover", lambda only: (mods, [], []))
    out = tmp_path / "RESULTS.md"
    assert runner.main(["--quick", "--out", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    for expected in ("## Machine", "| cores |", "| numpy |", "| pymunk |", "## Speed"):
        assert expected in text
    assert "| w | 5 us/call | p | not installed |" in text
    assert "| s | m | 1 |" in text and "quick mode" in text


def test_bin_example_is_the_generators_output() -> None:
    from importlib import resources

    from benchmarks.bench_bin import EXAMPLE, bin_document, bin_text

    shipped = (resources.files("contactmech") / "examples" / EXAMPLE).read_text(encoding="utf-8")
    assert shipped == bin_text(bin_document())
