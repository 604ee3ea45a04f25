"""The hypothesis profiles of tests/conftest.py and the fuzz test's own."""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

from hypothesis import settings


def test_ci_and_dev_profiles() -> None:
    ci, dev = settings.get_profile("ci"), settings.get_profile("dev")
    assert ci.derandomize is True and ci.deadline is None and ci.print_blob is True
    assert dev.derandomize is False and dev.deadline is None
    # Neither touches max_examples: both keep hypothesis' default of 100.
    assert ci.max_examples == dev.max_examples == settings.get_profile("default").max_examples


def test_the_loaded_profile_follows_the_ci_variable() -> None:
    on_ci = os.environ.get("CI", "").strip().lower() not in ("", "0", "false")
    assert settings.default.derandomize is on_ci
    assert settings.default.deadline is None


def test_fuzz_profiles_keep_their_own_settings() -> None:
    path = Path(__file__).resolve().parent / "cli" / "test_fuzz.py"
    spec = importlib.util.spec_from_file_location("fuzz_profiles_check", path)
    assert spec is not None and spec.loader is not None
    spec.loader.exec_module(importlib.util.module_from_spec(spec))
    fuzz, long = settings.get_profile("fuzz"), settings.get_profile("fuzz-long")
    assert fuzz.derandomize is True and fuzz.database is None
    assert long.derandomize is False and long.max_examples == 20_000
