"""``robobk run`` on a real arm: its Drake twin judges P12 against the mouth the camera
detected, not the twin's simulated person (who is not the one in front of the arm).

The serial port is a stand-in that forwards to the twin, and the supervisor's run is
replaced by the check itself: the command is wired up exactly as on the arm."""

from __future__ import annotations

import numpy as np
import pytest

from robobk import meal as meal_mod
from robobk.cli import main
from robobk.plants import serial as serial_mod
from robobk.supervisor import Supervisor


class StandInArm:
    """The SerialPlant of a real arm, reduced to forwarding to its twin."""

    made: list = []

    def __init__(self, port, options=None, twin=None, arm=None, require_stored_home=False,
                 limits=None):
        self.port, self.twin = port, twin
        StandInArm.made.append(self)
        self.link = type("Link", (), {"stats": {}})()

    def __getattr__(self, name):
        return getattr(self.__dict__["twin"], name)

    def snapshot(self):
        return {"port": self.port}

    def close(self):
        pass


def _recording(tmp_path):
    """A folder of frames standing in for the arm's camera (a real arm needs one)."""
    import cv2

    folder = tmp_path / "camera"
    folder.mkdir()
    cv2.imwrite(str(folder / "0000.png"), np.full((480, 640, 3), 128, np.uint8))
    return folder


def test_the_twin_of_a_real_arm_judges_p12_against_the_detected_mouth(monkeypatch, capsys,
                                                                        tmp_path):
    from tests.measured import measured_hardware_file

    seen = {}
    real_assemble = meal_mod.assemble

    def assemble(*args, **kwargs):
        seen["asm"] = a = real_assemble(*args, **kwargs)
        return a

    def run(sup, until, max_time, **kwargs):
        from robobk.kinematics import inverse, spoon_pitch
        from robobk.motion import trapezoid

        twin, meal = StandInArm.made[-1].twin, seen["asm"].meal
        twin.advance(0.1)
        seen["before"] = [e.data["property"] for e in twin.events() if e.name == "safety_violation"]
        # the camera places the mouth 40 mm in front of the spoon: the real person is right
        # there, while the twin's simulated one has left the view; the arm then moves the
        # spoon 35 mm towards it, into P12's keep-out sphere (the arm's doing)
        spoon = np.asarray(twin.spoon_W, float)
        meal.mouth = spoon + [0.04, 0.0, 0.0]
        q1 = inverse(spoon + [0.035, 0.0, 0.0], float(spoon_pitch(twin.q)),
                     twin.scenario.feeding.elbow, twin.arm)
        twin.move(trapezoid(twin.q, q1, twin.arm))
        twin.advance(1.5)
        seen["after"] = [e.data["property"] for e in twin.events() if e.name == "safety_violation"]
        return False

    monkeypatch.setattr(serial_mod, "SerialPlant", StandInArm)
    monkeypatch.setattr(meal_mod, "assemble", assemble)
    monkeypatch.setattr(Supervisor, "run", run)
    code = main(["run", "--port", "/dev/ttyROBOBK-TEST", "--camera", str(_recording(tmp_path)),
                 "--json", "--out", str(tmp_path / "run"), "--hardware", measured_hardware_file(tmp_path)])
    err = capsys.readouterr().err
    assert code == 1, err                                 # the stand-in run did not finish
    assert StandInArm.made[-1].twin is not None
    assert "P12" not in seen["before"]
    assert "P12" in seen["after"], seen


@pytest.mark.parametrize("argv", [["--no-camera"], []], ids=["no-camera", "twin's view"])
def test_a_real_arm_never_acts_on_the_twins_view_or_the_simulated_sensor(monkeypatch, capsys,
                                                                          tmp_path, argv):
    """On a real port the actions see the arm's own camera: ``--no-camera`` (the simulated
    sensor reading the twin's truth) and no ``--camera`` beside a twin (the twin's rendered
    view of an invented person) are refused before the port is opened."""
    StandInArm.made.clear()
    monkeypatch.setattr(serial_mod, "SerialPlant", StandInArm)
    from tests.measured import measured_hardware_file

    code = main(["run", "--port", "/dev/ttyROBOBK-TEST", *argv,
                 "--hardware", measured_hardware_file(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2 and "--camera: a real arm acts on its own camera" in err, err
    assert StandInArm.made == []


def test_a_meal_has_no_default_perception():
    """Ground truth never decides by default: a meal built without naming what its actions
    see is refused, so no runner falls back to the simulated sensor."""
    from robobk.config.poses import load_poses
    from robobk.config.scenario import default_scenario
    from robobk.feeding.actions import Meal

    with pytest.raises(TypeError, match="perception is required"):
        Meal(bites=1, poses=load_poses(), scenario=default_scenario())
