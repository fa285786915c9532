"""Fixtures for the firmware-in-the-loop tests: a fresh simulated Uno per test.

The harness and the ELF are built by ``make -C firmware sim`` when missing; a missing
avr-gcc or simavr is an error, never a skip.
"""

from __future__ import annotations

import pytest

from .fil_helpers import LIMIT_AT, configure_fast, home_all, sim_link

from robobk.hardware.sim import SimFirmware



@pytest.fixture
def sim():
    s = SimFirmware(limit_at=LIMIT_AT)
    yield s
    s.close()


@pytest.fixture
def link(sim):
    # generous reply timeout: on a loaded CI host the simulator process may be descheduled
    ln = sim_link(sim, timeout=0.3)
    yield ln
    ln.close()


@pytest.fixture
def ready(sim, link):
    """Enabled, configured for speed and homed."""
    configure_fast(link)
    home_all(link)
    link.drain_events()
    return link


