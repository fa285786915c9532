"""A person who lunges at the spoon, and a scoop that picks up nothing, on the firmware in
simavr: the Drake twin follows the firmware's steps, its person and its food drive the
emulated HX711, and the firmware — not the host, not the twin — decides.

The lunge: while the arm brings the spoon to the stand-off in front of the mouth, the person
lunges at it and presses it with 20 N; the firmware's CONTACT alarm halts the steps and turns the
drivers off, and no step pulse follows the contact's onset by more than one HX711 period plus
3 ms.  The empty scoop: the first scoop picks up nothing, the load the firmware reports says so,
and the scoop is made again (u3 after the second, weighed by the firmware's cell).
"""

from __future__ import annotations

import numpy as np
import pytest

from robobk.config.options import load_options
from robobk.config.poses import load_poses
from robobk.hardware.protocol_gen import F_CPU, LOADCELL_HZ
from robobk.motion import trapezoid
from robobk.plants.drake import DrakePlant, DrakePlantOptions
from robobk.plants.serial import SerialPlant
from robobk.sim.person import Behaviour, PersonScript, Trigger

#: the person lunges while the spoon still comes to the stand-off (80 mm from the mouth)
LUNGE = PersonScript(behaviours=[Behaviour("lunge", Trigger(spoon_within_m=0.08),
                                           duration_s=2.0, speed_mps=0.3, push_n=20.0)])


@pytest.fixture(scope="module")
def serial():
    poses = load_poses()
    twin = DrakePlant(person=LUNGE, options=DrakePlantOptions(camera=False), q0=poses["home"])
    p = SerialPlant("sim", options=load_options(None, poses["home"]), twin=twin)
    yield p
    p.close()


def test_an_empty_scoop_on_the_firmware_is_weighed_and_made_again(serial):
    from robobk.feeding.actions import Meal, Scoop, load_feeding_params
    from robobk.sim.perception import SimulatedPerception
    from robobk.supervisor.core import ActionContext

    from tests.robobk.test_drake_plant import _Sup

    poses = load_poses()
    serial.move(trapezoid(np.array(serial.joint_state().q), poses["pick_1"], serial.arm))
    while serial.joint_state().moving or serial.now() < 1.0:
        serial.advance(0.05)
        serial.events()
    serial.twin.empty_scoops = 1                       # the campaign's spoon_empty, on the twin
    meal = Meal(bites=1, poses=poses, scenario=serial.twin.scenario,
                params=load_feeding_params(), arm=serial.arm, perception=SimulatedPerception())
    sup = _Sup(serial)
    ctx = ActionContext(sup, "X3", "Scoop")
    act = Scoop(meal)
    act.start(ctx)
    t_end = serial.now() + 40.0
    while not sup.posted and serial.now() < t_end:
        serial.advance(0.05)
        for ev in serial.events():
            act.on_plant_event(ctx, ev)
        act.tick(ctx)
    assert sup.posted and sup.posted[0][0] == "u3", sup.posted
    assert sup.posted[0][1]["by"] == "load" and abs(sup.posted[0][1]["load_g"] - 10.0) < 0.3
    assert meal.scoops == 2                            # the empty one, then the loaded one


def _to(serial, q, scale=1.0):
    serial.move(trapezoid(np.array(serial.joint_state().q), q, serial.arm, scale))
    serial.advance(0.05)
    while serial.joint_state().moving:
        serial.advance(0.05)
        serial.events()


def test_a_lunge_at_the_approaching_spoon_is_the_firmwares_contact_halt(serial):
    from robobk.kinematics import inverse

    twin, arm = serial.twin, serial.arm

    def at(off):
        target = twin._mouth_W0 + np.array([-off, 0.0, 0.0])
        return np.array(inverse(target, 0.0, twin.scenario.feeding.elbow, arm), float)

    _to(serial, at(0.13))                          # in front of the face, out of its 0.1 m
    serial.move(trapezoid(np.array(serial.joint_state().q), at(0.067), arm, 0.05))  # the stand-off
    onset = contact = fault = None
    t_end = serial.now() + 30.0
    while serial.now() < t_end and fault is None:
        serial.advance(0.02)
        if onset is None and twin.person.lunging:
            onset = serial.now()
        if contact is None and abs(twin.load_reading().newtons) > twin._limits.contact_limit_n:
            now = serial.sim.status()
            contact, stepping = now.cycle, now.cycle - now.last_step < 0.05 * F_CPU
        for e in serial.events():
            if e.name == "fault":
                fault = e
    assert onset is not None and fault is not None and fault.data["code"] == "CONTACT", fault
    assert stepping                                    # the contact came mid-move
    st = serial.sim.status()
    assert not st.enabled and not serial.drives_enabled
    # the firmware halted by itself: no step pulse later than one sample period + 3 ms after
    # the force reached the emulated amplifier
    bound = (1.0 / LOADCELL_HZ + 0.003) * F_CPU
    assert st.last_step - contact <= bound, (st.last_step - contact) / F_CPU
    assert fault.time - onset < 0.5                    # 0.3 m/s over the 45 mm gap, then the cell
    # (P12 is not asserted here: the twin, stepped from the firmware's polled counters, has
    # seen the arm still creeping 0.1-0.2 mm/s into the keep-out at the contact, an open
    # question of the mirror's timing: docs/safety-case.md, H11 "Not covered yet")
