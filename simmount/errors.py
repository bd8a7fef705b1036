"""The one exception type for bad user input."""

from __future__ import annotations


class InputError(ValueError):
    """Bad input, reported as ``<file>: <field path>: <problem>; expected <what>``.

    The CLI prints the message and exits with code 2 (no traceback).
    """

    def __init__(self, file, field: str, problem: str, expected: str | None = None):
        self.file = str(file) if file is not None else "<input>"
        self.field = field
        self.problem = problem
        self.expected = expected
        msg = f"{self.file}: {field}: {problem}"
        if expected:
            msg += f"; expected {expected}"
        super().__init__(msg)


class SimulationError(RuntimeError):
    """A run that could not finish: divergence, a mount driven past its stop.

    The CLI prints the message and exits with code 3; files already written stay valid.
    """
