"""A real arm homes to the positions `robobk doctor` measured and stored, never to defaults.

The firmware in simavr stands in for the board behind a real port (its pty): the home
positions are saved in its EEPROM as doctor saves them, the board is reset (as opening the
Uno's port does) and `robobk run --port PTY` / :class:`SerialPlant` is pointed at it."""

from __future__ import annotations

import pytest

from robobk.cli import main
from robobk.errors import RobobkError
from robobk.hardware import Command, Config, Event
from robobk.plants.serial import SerialPlant, SerialPlantOptions

from .fil_helpers import sim_link

STORED = [-1234, -987, -456, 150]


def _store(sim, home):
    """What doctor does at its end: HOME_POSITION set and saved; then the board resets."""
    with sim_link(sim, timeout=0.3) as link:
        for ax in range(4):
            link.command(Command.SET_CONFIG, Config.HOME_POSITION, ax, home[ax])
        link.command(Command.SAVE_CONFIG)
        ev = link.wait_event(Event.CONFIG_SAVED, timeout=5.0)
        assert ev.fields["ok"] == 1
    sim.reset()


def _untouched(sim):
    st = sim.status()
    assert not st.enabled and st.steps == (0,) * len(st.steps)    # no enable, no step


def test_run_refuses_home_positions_the_board_does_not_hold(sim, tmp_path, capsys):
    _store(sim, STORED)
    hw = tmp_path / "hardware.yaml"
    # a file from another board (or an old doctor run): it disagrees with the EEPROM
    hw.write_text("home_steps: [-1200, -987, -456, 150]\npark_steps: [0, 1000, -1500, 0]\n")
    code = main(["run", "--port", sim.port, "--bites", "1", "--no-twin", "--hardware", str(hw)])
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err
    assert "found the file's [-1200, -987, -456, 150] and the board's [-1234, -987, -456, 150]" in err
    assert "run robobk doctor --port" in err and "nothing moved" in err
    _untouched(sim)


def test_the_plant_starts_when_the_board_and_the_file_agree(sim):
    _store(sim, STORED)
    bad = SerialPlantOptions(home_steps=(0, 0, 0, 0), home_on_start=False)
    with pytest.raises(RobobkError, match=r"the board's \[-1234, -987, -456, 150\]"):
        SerialPlant(sim.port, options=bad, require_stored_home=True)
    _untouched(sim)
    good = SerialPlantOptions(home_steps=tuple(STORED), home_on_start=False)
    plant = SerialPlant(sim.port, options=good, require_stored_home=True)
    try:
        assert plant.link.command(Command.GET_CONFIG, Config.HOME_POSITION, 0)["value"] == STORED[0]
    finally:
        plant.close()


def test_an_erased_eeprom_is_not_the_measured_home(sim):
    # a reflashed board (avrdude erases the EEPROM): defaults in RAM, the file's values refused
    opts = SerialPlantOptions(home_steps=tuple(STORED), home_on_start=False)
    with pytest.raises(RobobkError, match=r"the board's \[0, 0, 0, 0\] \(its EEPROM: all zeros "
                                          r"when erased"):
        SerialPlant(sim.port, options=opts, require_stored_home=True)
    _untouched(sim)
