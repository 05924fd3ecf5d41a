"""Where the robot descriptions and the meshes they reference are installed."""

from __future__ import annotations

import importlib.metadata
from functools import cache
from pathlib import Path

from wbc.exceptions import ResourceNotFound

_PACKAGE_DIR = Path(__file__).resolve().parents[1]


@cache
def example_robot_data_share() -> Path:
    """``share/`` folder of the installed ``example-robot-data`` (holds its meshes).

    Mesh references ``package://example-robot-data/...`` resolve against it.
    """
    try:
        files = importlib.metadata.files("example-robot-data") or []
    except importlib.metadata.PackageNotFoundError as exc:
        raise ResourceNotFound(
            "the package example-robot-data is not installed; `pip install example-robot-data`"
        ) from exc
    for file in files:
        if file.name == "package.xml" and file.parent.name == "example-robot-data":
            return Path(file.locate()).resolve().parents[1]
    raise ResourceNotFound("example-robot-data is installed but its share/ folder was not found")


def data_dir(kind: str) -> Path:
    """Folder of bundled data ``kind`` (``robots`` or ``configs``).

    A wheel carries them as ``wbc/data/<kind>``; a source checkout has them at its root.
    """
    for candidate in (_PACKAGE_DIR / "data" / kind, _PACKAGE_DIR.parent / kind):
        if candidate.is_dir():
            return candidate
    raise ResourceNotFound(f"bundled folder {kind!r} not found next to the wbc package")


def icub_urdf() -> Path:
    """Path of the project's 32-joint iCub description ``robots/icub.urdf``."""
    return data_dir("robots") / "icub.urdf"
