"""The record every model check returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


__all__ = ["Check", "seed_reference", "SEED_REFERENCE"]

SEED_REFERENCE = Path(__file__).with_name("seed_reference.yaml")


@dataclass
class Check:
    """One line of the model report.

    Attributes
    ----------
    id : str
        Stable identifier (``"fk.drake_agreement"``).
    text : str
        What was checked, in words, with the numbers.
    passed : bool
    value, limit
        The measured figure and the bound it was held against (numbers or
        short strings; ``None`` when not applicable).
    details : dict
        Extra figures for the HTML report (not in ``--json``'s summary).
    """

    id: str
    text: str
    passed: bool
    value: Any = None
    limit: Any = None
    details: dict = field(default_factory=dict)

    def summary(self) -> dict:
        return {"id": self.id, "text": self.text, "passed": bool(self.passed),
                "value": _plain(self.value), "limit": _plain(self.limit)}


def _plain(v):
    try:
        import numpy as np

        if isinstance(v, np.generic):
            return v.item()
        if isinstance(v, np.ndarray):
            return v.tolist()
    except ImportError:  # pragma: no cover
        pass
    return v


def seed_reference() -> dict:
    """The seed's reference figures (``seed_reference.yaml``)."""
    from petri.yamlio import load_yaml

    return load_yaml(SEED_REFERENCE).data
