"""Where the package's data (config/, msg_schemas/) lives at run time.

Searched in order: ``$NL2LTL_ROS_SHARE`` (a folder holding ``config/`` and
``msg_schemas/``), the source tree (editable installs, tests), the ament/pip
data_files install ``<prefix>/share/nl2ltl_ros``, and the ament index when a
ROS install provides one.
"""

from __future__ import annotations

import os
import sys
from functools import lru_cache
from pathlib import Path

PACKAGE = "nl2ltl_ros"


def _candidates() -> list[Path]:
    out = []
    env = os.environ.get("NL2LTL_ROS_SHARE")
    if env:
        out.append(Path(env))
    out.append(Path(__file__).resolve().parent.parent)  # source checkout
    out.append(Path(sys.prefix) / "share" / PACKAGE)
    try:  # a colcon/ament install; ament_index_python is plain Python, no rclpy
        from ament_index_python.packages import get_package_share_directory

        out.append(Path(get_package_share_directory(PACKAGE)))
    except Exception:  # noqa: BLE001 - not on a ROS install, or package not indexed
        pass
    return out


@lru_cache(maxsize=None)
def share_dir() -> Path:
    for c in _candidates():
        if (c / "config" / "domains").is_dir():
            return c
    raise FileNotFoundError(
        "cannot find nl2ltl_ros's config/ folder; set NL2LTL_ROS_SHARE to the folder holding it"
    )


def config_dir() -> Path:
    return share_dir() / "config"


def schema_dir() -> Path:
    return share_dir() / "msg_schemas"


def user_cache_dir() -> Path:
    """Per-user cache (trained demo model, synthesized corpora)."""
    env = os.environ.get("NL2LTL_ROS_CACHE")
    if env:
        return Path(env)
    from platformdirs import user_cache_dir as _ucd

    return Path(_ucd(PACKAGE))


def default_model_dir(domain: str = "drone") -> Path:
    """Where ``nl2ltl-ros demo`` trains the embedded model for ``domain`` (the nodes' default)."""
    return user_cache_dir() / "models" / f"{domain}-embedded"
