"""The testbench's error hierarchy; each carries the exit status the CLI returns for it."""


class TestbenchError(Exception):
    """Base of the testbench's errors. `exit_code` is the CLI's exit status for it."""

    exit_code = 2


class BadInputError(TestbenchError):
    """The user's input (arguments, files) cannot be used; nothing was done. Exit 2."""

    exit_code = 2


class ScenarioError(BadInputError):
    """A scenario file that does not follow testbench/v1. Messages read `FILE:LINE: message`."""


class MissingDependencyError(BadInputError):
    """An optional extra is not installed; the message names the `pip install` to run."""


class RuntimeFault(TestbenchError):
    """A fault while running (driver, sensor), raised after a safe stop. Exit 3."""

    exit_code = 3


class DriverError(RuntimeFault):
    """A base, camera or pose driver failed or the device stopped answering."""


class SensorFault(RuntimeFault):
    """A sensor went silent for longer than allowed."""
