"""Fixtures shared by every test module."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest

from foonplan.kb.layout import DATA_ENV, DataLayout

REPO = Path(__file__).resolve().parent.parent


def _shared_data_dir() -> Path | None:
    configured = os.environ.get(DATA_ENV)
    if configured:
        return Path(configured).resolve()
    beside = REPO.parent / "shared" / "data"
    return beside if beside.is_dir() else None


def pytest_configure(config: pytest.Config) -> None:
    """A private cache dir for the whole run, set before any fixture: no test reads a user's real cache."""
    os.environ["FOONPLAN_CACHE_DIR"] = tempfile.mkdtemp(prefix="foonplan-test-cache-")


@pytest.fixture(scope="session")
def shared_data() -> DataLayout:
    """The real data (../shared/data or $FOONPLAN_DATA). Missing data fails the test, loudly: never a skip."""
    root = _shared_data_dir()
    if root is None or not DataLayout(root).has_subgraphs():
        pytest.fail(
            f"the shared FOON data is missing (looked at ${DATA_ENV}={os.environ.get(DATA_ENV)!r} and "
            f"{REPO.parent / 'shared' / 'data'}); run the tests with {DATA_ENV}=../shared/data",
            pytrace=False,
        )
    return DataLayout(root)
