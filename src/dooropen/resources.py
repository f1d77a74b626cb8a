"""Where the project's data lives: the upstream PR2 description and the project's own assets."""

from __future__ import annotations

import importlib.metadata
from functools import cache
from pathlib import Path

from dooropen.exceptions import DoorOpenError

__all__ = [
    "assets_dir",
    "erd_share_dir",
    "pr2_description_dir",
    "pr2_srdf_path",
    "pr2_urdf_path",
    "pr2_xml_path",
]


@cache
def erd_share_dir() -> Path:
    """Return `<prefix>/share` of example-robot-data (pass it as Pinocchio's `package_dirs`)."""
    dist = importlib.metadata.distribution("example-robot-data")
    share = Path(str(dist.locate_file("cmeel.prefix/share")))
    if not (share / "example-robot-data").is_dir():
        raise DoorOpenError(f"example-robot-data is installed but {share} holds no robots")
    return share


def pr2_description_dir() -> Path:
    """Return the upstream `pr2_description` folder (urdf/, srdf/, meshes/)."""
    return erd_share_dir() / "example-robot-data" / "robots" / "pr2_description"


def pr2_urdf_path() -> Path:
    """Return the upstream PR2 URDF (fixed base; mesh URIs are `package://`)."""
    return pr2_description_dir() / "urdf" / "pr2.urdf"


def pr2_srdf_path() -> Path:
    """Return the upstream PR2 SRDF (groups, tuck states, `disable_collisions`)."""
    return pr2_description_dir() / "srdf" / "pr2.srdf"


@cache
def assets_dir() -> Path:
    """Return the project's `assets/` folder (installed copy first, then the source checkout)."""
    here = Path(__file__).resolve().parent
    for candidate in (here / "_assets", here.parents[1] / "assets"):
        if (candidate / "pr2" / "pr2.xml").is_file():
            return candidate
    raise DoorOpenError(
        f"cannot find the dooropen assets (looked in {here / '_assets'} and "
        f"{here.parents[1] / 'assets'}); reinstall the package"
    )


def pr2_xml_path() -> Path:
    """Return the MJCF of the PR2 (robot only), `assets/pr2/pr2.xml`."""
    return assets_dir() / "pr2" / "pr2.xml"
