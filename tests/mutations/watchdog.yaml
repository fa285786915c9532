# The watchdog chain of safety case H5 (docs/supervisor.md, "The watchdog chain"): the host
# watchdog every runner starts, when it fires, and the link's heartbeat tied to the loop.
mutations:
  - id: runner-starts-no-host-watchdog
    mechanism: the one assembly (every runner) gives the supervisor no host watchdog and gates no heartbeat
    file: robobk/meal.py
    find: "    sup.watchdog = Watchdog(sup, HOST_WATCHDOG_S, clock=plant.now)\n    bind = getattr(plant, \"bind_watchdog\", None)\n    if bind is not None:\n        bind(sup.watchdog)\n"
    replace: "    pass\n"
    kills:
      - tests/robobk/test_watchdog_chain.py::test_the_assembly_starts_the_host_watchdog_on_the_plants_clock

  - id: host-watchdog-on-the-wall-clock
    mechanism: the host watchdog measures the loop's silence on the wall clock, not the plant's
    file: robobk/meal.py
    find: |
      sup.watchdog = Watchdog(sup, HOST_WATCHDOG_S, clock=plant.now)
    replace: |
      sup.watchdog = Watchdog(sup, HOST_WATCHDOG_S)
    kills:
      - tests/robobk/test_watchdog_chain.py::test_the_assembly_starts_the_host_watchdog_on_the_plants_clock

  - id: host-watchdog-twice-its-timeout
    mechanism: the host watchdog fires at twice its timeout
    file: robobk/supervisor/watchdog.py
    find: |
      if quiet >= self.timeout_s and self._armed:
    replace: |
      if quiet >= 2 * self.timeout_s and self._armed:
    kills:
      - tests/robobk/test_watchdog_chain.py::test_the_host_watchdog_fires_at_its_timeout_not_later

  - id: host-watchdog-fires-once-only
    mechanism: a kick does not re-arm a tripped host watchdog (a second hang posts no u8)
    file: robobk/supervisor/watchdog.py
    find: "        self._last = self.clock()\n        self._armed = True\n"
    replace: "        self._last = self.clock()\n"
    kills:
      - tests/robobk/test_watchdog_chain.py::test_alive_holds_until_the_timeout_and_a_kick_rearms_the_watchdog

  - id: supervisor-step-does-not-kick
    mechanism: the supervisor loop's step starts its watchdog but never kicks it (a live loop trips it)
    file: robobk/supervisor/core.py
    find: "                wd.start()\n            wd.kick()\n"
    replace: "                wd.start()\n"
    kills:
      - tests/robobk/test_watchdog_chain.py::test_a_live_loop_never_trips_the_host_watchdog

  - id: link-heartbeat-ignores-the-loop
    mechanism: the link's heartbeat keeps the firmware's watchdog fed while the supervisor loop hangs
    file: robobk/hardware/link.py
    find: "                if alive is not None and not alive():\n                    continue                   # the loop hangs: let the firmware's watchdog fire\n"
    replace: "                pass\n"
    kills:
      - tests/robobk/test_watchdog_chain.py::test_the_link_heartbeat_beats_on_its_clock_and_only_while_the_loop_is_alive

  - id: link-heartbeat-on-the-wall-clock
    mechanism: the link's heartbeat period is measured on the wall clock while the firmware runs on simulated time
    file: robobk/hardware/link.py
    find: |
      if self.clock() - self._last_tx >= period:
    replace: |
      if time.monotonic() - self._last_tx >= period:
    kills:
      - tests/robobk/test_watchdog_chain.py::test_the_link_heartbeat_beats_on_its_clock_and_only_while_the_loop_is_alive
