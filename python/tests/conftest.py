"""Shared fixtures of the Python package's tests; figures that benchmarks record are printed in
pytest's summary (they are measurements, never pass/fail criteria)."""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

FIGURES = []


def record_figure(line):
    """Keep `line` for the summary at the end of the run."""
    FIGURES.append(line)


def pytest_terminal_summary(terminalreporter):
    if FIGURES:
        terminalreporter.section("rotorcrack Python figures")
        for line in FIGURES:
            terminalreporter.write_line(line)


@pytest.fixture(scope="session")
def cli():
    """Run the `rotorcrack` binary (ROTORCRACK_BIN, else the one on PATH) and return stdout."""
    binary = os.environ.get("ROTORCRACK_BIN") or shutil.which("rotorcrack")
    if not binary or not Path(binary).exists():
        pytest.skip("the rotorcrack binary is needed (set ROTORCRACK_BIN)")

    def run(*args, json_out=False):
        done = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return json.loads(done.stdout) if json_out else done.stdout

    return run
