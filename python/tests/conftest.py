"""Paths and fixtures shared by the tests: the repository's fixtures (tests/fixtures) and
experiment files, and the real server (target/debug/swarmcontrol, or $SWARMCONTROL_BIN)."""

import json
import os
import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]
FIXTURES = REPO / "tests" / "fixtures"
HERE = pathlib.Path(__file__).resolve().parent


def fixture(name):
    return json.loads((FIXTURES / name).read_text())


@pytest.fixture(scope="session")
def server():
    from server import Server

    binary = os.environ.get("SWARMCONTROL_BIN", str(REPO / "target" / "debug" / "swarmcontrol"))
    s = Server(binary, REPO, experiments=HERE / "experiments")
    yield s
    s.stop()
