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

# Every log is keyed with the installation's log key (docs/supervisor-log.md): the suite keys
# its logs with a key of its own, created on first use in a temporary directory (inherited by
# every process it starts), never the one in the home directory.
import os  # noqa: E402
import tempfile  # noqa: E402

os.environ["ROBOBK_LOG_KEY"] = os.path.join(tempfile.mkdtemp(prefix="robobk-test-logkey-"),
                                            "log.key")
