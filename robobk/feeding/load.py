"""The meal's decisions from the spoon's load cell (:mod:`robobk.plants.loadcell`).

``u3`` (the scoop is loaded) when the median of ``samples`` fresh readings after the scoop is
at least ``portion_min_g``; too little: scoop again, up to ``feeding.scoop_retries``, then
pause and ask the person (``u10``).  ``u6`` (the bite is taken) when, held at the mouth, the
load falls ``bite_drop_g`` below the most the hold has read (a spoon that arrives empty is
retracted at once, no bite counted) (the median of ``samples`` fresh
readings each time, so one odd sample decides nothing).  A contact beyond the limit is the
plants' own (the firmware's CONTACT alarm, the Drake plant's cell): ``fault`` → ``u8``.

A plant without a cell (``load_reading`` missing) keeps the old decisions: the perception's
``spoon_loaded`` and the plant's ``bite_taken``.  A plant *with* one decides from it only:
the simulated person's ``bite_taken`` is then scoring, never a signal.

Examples
--------
>>> from robobk.plants.loadcell import LoadReading
>>> readings = iter([LoadReading(0.0, 0.098, 1), LoadReading(0.0125, 0.098, 1),
...                  LoadReading(0.0125, 0.099, 2), LoadReading(0.025, 0.097, 3)])
>>> w = Weigh(lambda: next(readings), samples=3)
>>> [None if (g := w.step()) is None else round(g, 1) for _ in range(4)]
[None, None, None, 10.0]
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

from pydantic import Field

from ..supervisor.core import Action

__all__ = ["LoadParams", "Weigh", "cell_of", "HoldForBite"]


@dataclass(frozen=True)
class LoadParams:
    """The load decisions (``models/supervisor.yaml``, key ``feeding.load``)."""

    portion_min_g: Annotated[float, Field(gt=0, le=200.0)] = 5.0
    bite_drop_g: Annotated[float, Field(gt=0, le=200.0)] = 4.0
    samples: Annotated[int, Field(ge=1, le=40)] = 3

    def __post_init__(self):
        if self.bite_drop_g > self.portion_min_g:
            # a bite of the smallest portion the scoop accepts must be seen
            raise ValueError(f"bite_drop_g ({self.bite_drop_g:g}) must be at most "
                             f"portion_min_g ({self.portion_min_g:g})")


def cell_of(plant):
    """The plant's ``load_reading`` (a callable), or ``None`` when it has no load cell.
    (SerialPlant defines its own, from STATUS, so it never reaches its twin's.)"""
    read = getattr(plant, "load_reading", None)
    return read if callable(read) else None


class Weigh:
    """The median of the last ``samples`` fresh, healthy readings of ``read()`` (grams), once
    there are that many (one odd sample decides nothing); ``dead`` once a reading says the
    amplifier is dead."""

    def __init__(self, read, samples: int):
        self.read, self.samples = read, samples
        self.values: list[float] = []
        self.peak_g = None
        self.dead = False
        self._seq = None

    def step(self) -> float | None:
        r = self.read()
        if not r.healthy:
            self.dead = True
            return None
        if r.seq != self._seq:
            self._seq = r.seq
            self.values.append(r.grams)
            del self.values[:-self.samples]
        if len(self.values) < self.samples:
            return None
        g = sorted(self.values)[len(self.values) // 2]
        self.peak_g = g if self.peak_g is None else max(self.peak_g, g)
        return g


class HoldForBite(Action):
    """Hold still; with a load cell the bite is the load falling ``bite_drop_g`` below the
    most the hold has read; without one, the plant's ``bite_taken`` (a button on the arm).
    A spoon that arrives with less than ``portion_min_g`` on it (the food fell on the way)
    is not held out for the timeout: ``u6`` at once, marked ``empty`` and not counted as a
    bite, so the arm retracts and scoops again."""

    def __init__(self, meal):
        self.meal = meal
        self._weigh = None

    def start(self, ctx):
        read = cell_of(ctx.plant)
        self._weigh = None if read is None else Weigh(read, self.meal.params.load.samples)

    def tick(self, ctx):
        w = self._weigh
        if w is None:
            return
        first = w.peak_g is None
        g = w.step()
        if g is not None and first and g < self.meal.params.load.portion_min_g:
            self._weigh = None
            ctx.emit("u6", by="load", empty=True, load_g=round(g, 2))
            return
        if g is not None and g <= w.peak_g - self.meal.params.load.bite_drop_g:
            self._weigh = None
            self._bite(ctx, by="load", load_g=round(g, 2), held_g=round(w.peak_g, 2))

    def on_plant_event(self, ctx, ev):
        if ev.name == "bite_taken" and self._weigh is None and cell_of(ctx.plant) is None:
            self._bite(ctx, by="plant")

    def _bite(self, ctx, **why):
        self.meal.bites_delivered += 1
        self.meal.bite_times.append(ctx.now())
        ctx.emit("u6", bite=self.meal.bites_delivered, **why)
