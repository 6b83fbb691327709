"""Fixtures for the Python module's tests: the `mast` program of the same build (MAST_BINARY,
set by CTest) to compare with, and the source tree's shipped configs."""
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def mast_cli():
    binary = os.environ.get("MAST_BINARY")
    if not binary:
        pytest.fail("MAST_BINARY (the mast program of this build) is not set; run through ctest")

    def run(*args, check=True):
        r = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"mast {' '.join(map(str, args))} exited {r.returncode}: {r.stderr}")
        return r

    def run_json(*args):
        return json.loads(run(*args).stdout)

    run.json = run_json
    return run
