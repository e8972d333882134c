"""The bundled scenes and scene lookup by path or name.

The scene files live in the repository's top-level ``scenes/`` folder; a built wheel ships them
as ``rs_ompl/scenes`` (``pyproject.toml`` maps the folder as package data), found here through
``importlib.resources``. A source checkout (``PYTHONPATH`` or an editable install) uses the
folder itself.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path


def scenes_dir() -> Path:
    """The folder of the bundled scene files (installed package data, else the checkout's)."""
    installed = Path(str(resources.files("rs_ompl").joinpath("scenes")))
    if installed.is_dir():
        return installed
    return Path(__file__).resolve().parents[2] / "scenes"


def bundled_scenes() -> list[Path]:
    """The bundled JSON scene files, sorted by name."""
    return sorted(scenes_dir().glob("*.json"))


def resolve_scene(name: str) -> Path:
    """A scene file from a path or the name of a bundled scene; ``ValueError`` naming SCENE."""
    path = Path(name)
    if path.is_file():
        return path
    if path.exists():
        raise ValueError(f"SCENE: not a file: {name!r}")
    for candidate in bundled_scenes():
        if candidate.stem == name:
            return candidate
    raise ValueError(f"SCENE: no such file or bundled scene: {name!r} (see 'rs-ompl scenes')")
