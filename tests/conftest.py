import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


@pytest.fixture(scope="session")
def root():
    return ROOT


def lmpsed_cmd(*args):
    """The installed ``lmpsed`` command of this environment."""
    return [str(BIN / "lmpsed"), *map(str, args)]


def mpirun_cmd(n, *args):
    return [str(BIN / "mpirun"), "-np", str(n), *map(str, args)]
