"""Settings shared by the whole test suite."""

from hypothesis import HealthCheck, settings

# The suite runs with two workers on two cores beside Drake and simavr: a
# per-example time limit would fail examples for the machine's load, not for
# the code.  Speed is measured in `make bench`, never in tests.
settings.register_profile(
    "robobk",
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.load_profile("robobk")
