"""Shared fixtures: the repository, the CLI binary, the shipped vehicles."""

import csv
import io
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
VEHICLES = sorted((ROOT / "vehicles").glob("*.toml"))
EXAMPLES = sorted((ROOT / "vehicles" / "examples").glob("*.toml"))


def _cli_path():
    """The `tipover` binary: $TIPOVER_BIN, or the release build (built here
    if it is missing, with one job: the machines this runs on are small)."""
    env = os.environ.get("TIPOVER_BIN")
    if env:
        return pathlib.Path(env)
    path = ROOT / "target" / "release" / "tipover"
    if not path.exists():
        subprocess.run(
            ["cargo", "build", "--release", "-q", "-p", "tipover-cli"],
            cwd=ROOT,
            check=True,
            env={**os.environ, "CARGO_BUILD_JOBS": os.environ.get("CARGO_BUILD_JOBS", "1")},
        )
    return path


@pytest.fixture(scope="session")
def cli():
    """Run the CLI with arguments; returns (exit code, stdout, stderr)."""
    path = _cli_path()

    def run(*args, stdin=None):
        p = subprocess.run(
            [str(path), *map(str, args)],
            cwd=ROOT,
            input=stdin,
            capture_output=True,
            text=True,
        )
        return p.returncode, p.stdout, p.stderr

    return run


def read_csv(text):
    """Rows of a CSV table with a header, as dictionaries of strings;
    lines starting with '#' are left out."""
    lines = [l for l in text.splitlines() if not l.startswith("#")]
    return list(csv.DictReader(io.StringIO("\n".join(lines))))


def fixed(x, decimals):
    """A number as the CLI's tables write it: fixed decimals, and never a
    negative zero (`num` in crates/tipover-cli/src/output.rs). Python's
    formatting, like Rust's, rounds the exact binary value."""
    s = f"{x:.{decimals}f}"
    if s.startswith("-") and set(s[1:]) <= set("0."):
        return s[1:]
    return s


def rust_round(x, decimals):
    """`round` of crates/tipover-cli/src/output.rs: x scaled by 10^decimals,
    rounded half away from zero, scaled back, never -0.0."""
    import math

    k = 10.0**decimals
    scaled = x * k
    if not math.isfinite(scaled):
        return x
    r = math.trunc(scaled)
    if abs(scaled - r) >= 0.5:
        r += math.copysign(1.0, scaled)
    return (r / k) + 0.0
