"""Shared fixtures: the repository, and the command line built from it (to
compare what Python gives with what `shoal` writes)."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path
from typing import List

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `shoal` binary of this checkout, brought up to date with cargo
    (a test compares what Python gives with what the command line gives)."""
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    exe = target / "release" / "shoal"
    if shutil.which("cargo"):
        subprocess.run(
            ["cargo", "build", "--release", "--locked", "--bin", "shoal"],
            cwd=ROOT,
            check=True,
            capture_output=True,
        )
    if not exe.exists():
        pytest.skip("the command line is not built and cargo is not there to build it")
    return exe


def run_cli(cli: Path, args: List[str], cwd: Path, ok: bool = True) -> subprocess.CompletedProcess:
    """Runs `shoal ARGS` in `cwd`; with `ok`, checks that it succeeded."""
    p = subprocess.run(
        [str(cli), *args], cwd=cwd, capture_output=True, text=True, timeout=600
    )
    if ok and p.returncode != 0:
        raise AssertionError(f"shoal {' '.join(args)} failed ({p.returncode}): {p.stderr}")
    return p


def cli_error(cli: Path, args: List[str], cwd: Path) -> str:
    """The one-line message the command line gives for bad input (without
    `error: `)."""
    p = run_cli(cli, args, cwd, ok=False)
    assert p.returncode in (1, 2), (p.returncode, p.stderr)
    line = p.stderr.strip().splitlines()[-1]
    assert line.startswith("error: "), line
    return line[len("error: "):]
