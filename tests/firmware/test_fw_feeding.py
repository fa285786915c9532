"""`robobk run --port sim`: a whole feeding cycle on the simulated firmware, Drake as the twin.

Takes about 50 s of wall time (the firmware runs in real time); it is the end-to-end proof
that the supervisor, SerialPlant, the link, the protocol and the firmware work together.
"""

from __future__ import annotations

import json

from robobk.cli import main


def test_feeding_cycle_on_the_simulated_firmware(capsys, tmp_path):
    log = tmp_path / "run.jsonl"
    # the simulator runs at real time at best; on a loaded CI host it runs slower, so the
    # net's wall-clock place timeouts (X4: 20 s for a face search) are stretched
    rc = main(["run", "--port", "sim", "--bites", "1", "--json", "--log", str(log),
               "--timeout-scale", "3"])
    out = json.loads(capsys.readouterr().out)
    assert out["trail"] == ["X0", "X1", "X2", "X3", "X4", "X5", "X6", "X7", "X0"], out
    assert rc == 0
    assert out["bites_delivered"] == 1
    assert out["violations"] == []            # the twin's runtime safety checks held
    assert out["rejected"] == 0
    assert out["link"]["reconnects"] == 0
    records = [json.loads(line) for line in log.read_text().splitlines()]
    assert records[0]["kind"] == "start" and records[-1]["kind"] == "end"
    # the plant that ran was the firmware: its snapshot carries motor steps and homing
    assert records[-1]["plant"]["homed"] == 0x0F
