"""Where the project's data lives: the one place that resolves ``models/`` and ``firmware/``.

``models/`` is package data of :mod:`robobk` (``robobk/models`` links to the top-level
``models/`` in a checkout, and is a copy of it in a built wheel), found with
:mod:`importlib.resources`, so an installed, non-editable RoboBK finds its nets, URDF and
scene wherever it runs.  ``firmware/`` (its sources, built for ``robobk run --port sim``)
exists only in a checkout.

>>> (MODELS_DIR / "feeding.net.yaml").is_file()
True
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

__all__ = ["MODELS_DIR", "FIRMWARE_DIR", "NET_FILE", "SUPERVISOR_FILE", "check_writable"]

# resolved: in a checkout the link's target, so messages name models/..., not robobk/models/...
MODELS_DIR = Path(str(files("robobk").joinpath("models"))).resolve()
FIRMWARE_DIR = Path(__file__).resolve().parents[2] / "firmware"
NET_FILE = MODELS_DIR / "feeding.net.yaml"
SUPERVISOR_FILE = MODELS_DIR / "supervisor.yaml"


def check_writable(path, option: str) -> Path:
    """``path`` if a file can be created or replaced there; else :class:`RobobkError` naming
    ``option`` (exit 2).  Probes the nearest existing directory with a temporary file it
    removes at once (``os.access`` says yes to root everywhere), so a run can refuse an
    unwritable ``--log`` or ``--write`` before a serial port is opened."""
    import tempfile

    from ..errors import RobobkError

    p = Path(path)
    if p.is_dir():
        raise RobobkError(f"{option} {p}: expected a file, found a directory")
    parent = next((q for q in p.absolute().parents if q.exists()), None)
    if parent is None or not parent.is_dir():
        raise RobobkError(f"{option} {p}: expected a file in a directory, found "
                          f"{parent} is not a directory")
    try:
        if p.exists():
            with open(p, "ab"):
                pass
        else:
            with tempfile.TemporaryFile(dir=parent):
                pass
    except OSError as exc:
        raise RobobkError(f"{option} {p}: expected a writable place, found "
                          f"{(exc.strerror or 'an OS error').lower()}") from None
    return p
