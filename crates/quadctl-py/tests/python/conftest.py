"""Shared fixtures: the CLI binary the Python results are compared with."""

import os
import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[4]


@pytest.fixture(scope="session")
def quadctl_bin() -> pathlib.Path:
    """The `quadctl` binary: $QUADCTL_BIN, else target/release/quadctl of this checkout.

    A missing binary fails the test (it does not skip it): scripts/test builds it first.
    """
    path = pathlib.Path(os.environ.get("QUADCTL_BIN", REPO / "target" / "release" / "quadctl"))
    if not path.is_file():
        pytest.fail(
            f"the quadctl binary is not at {path}: run `cargo build --release -p quadctl-cli` "
            "or set QUADCTL_BIN"
        )
    return path
