"""Fixtures: the repository's folders and the command line, for comparing the package with it."""

import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"


@pytest.fixture(scope="session")
def docs():
    return DOCS


@pytest.fixture(scope="session")
def cli():
    """The `wheelrail` command line: $WHEELRAIL_CLI, else built here (release, feature cli)."""
    given = os.environ.get("WHEELRAIL_CLI")
    if given:
        return given
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("no cargo to build the command line with (set WHEELRAIL_CLI)")
    subprocess.run(
        [cargo, "build", "--release", "--features", "cli", "--bin", "wheelrail"],
        cwd=ROOT,
        check=True,
    )
    return str(ROOT / "target" / "release" / "wheelrail")


def run_cli(cli, *args, cwd=None):
    """Runs the command line; a failure shows what it printed."""
    p = subprocess.run([cli, *map(str, args)], cwd=cwd, capture_output=True, text=True)
    assert p.returncode == 0, f"wheelrail {' '.join(map(str, args))}: exit {p.returncode}\n{p.stderr}"
    return p
