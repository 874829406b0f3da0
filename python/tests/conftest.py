"""Shared helpers: the gundamq CLI binary the equivalence tests run as an
independent reference (the Rust program, not the binding)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def find_cli():
    """`GUNDAMQ_BIN`, else the newest release build in the usual target
    folders (`$CARGO_TARGET_DIR`, `target/`, `.ci/run`'s cache), else PATH."""
    given = os.environ.get("GUNDAMQ_BIN")
    if given:
        return given
    dirs = [os.environ.get("CARGO_TARGET_DIR"), str(ROOT / "target"), str(Path.home() / ".cache/gundamq/target")]
    found = [Path(d) / "release" / "gundamq" for d in dirs if d]
    found = [p for p in found if p.is_file()]
    if found:
        return str(max(found, key=lambda p: p.stat().st_mtime))
    return shutil.which("gundamq")


@pytest.fixture(scope="session")
def cli():
    exe = find_cli()
    if exe is None:
        message = "the gundamq CLI was not found (build it with `cargo build --release` or set GUNDAMQ_BIN)"
        if os.environ.get("GUNDAMQ_REQUIRE_CLI") == "1":
            pytest.fail(message)
        pytest.skip(message)

    def run(*args: str) -> str:
        done = subprocess.run([exe, *args], capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr
        return done.stdout

    def json_lines(*args: str):
        return [json.loads(line) for line in run(*args).splitlines()]

    run.json_lines = json_lines
    return run
