"""Shared fixtures.

Every test run gets its own random ROS_DOMAIN_ID and keeps DDS discovery on
loopback, so parallel runs on one machine (and CI) never see each other.  This
runs at import time, before any test can initialise rclpy.
"""

from __future__ import annotations

import os
import random
from pathlib import Path

import pytest

os.environ["ROS_DOMAIN_ID"] = str(random.SystemRandom().randint(1, 100))
os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
os.environ.setdefault("HF_HUB_OFFLINE", "1")
os.environ.setdefault("TRANSFORMERS_OFFLINE", "1")

REPO = Path(__file__).resolve().parent.parent


def _datasets() -> Path:
    env = os.environ.get("NL2LTL_DATASETS")
    return Path(env) if env else REPO.parent / "shared" / "datasets"


@pytest.fixture(scope="session")
def datasets_dir() -> Path:
    """``../shared/datasets`` (or $NL2LTL_DATASETS); read at run time, never copied."""
    d = _datasets()
    if not (d / "drone" / "canonical.json").is_file():
        pytest.skip(f"datasets not found at {d} (set NL2LTL_DATASETS)")
    return d


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return REPO
