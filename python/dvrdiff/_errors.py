"""The exceptions of dvrdiff: one class per kind of failure, each carrying the command's
one-line message and the exit code the command line gives for it (docs/python.md)."""


class Error(Exception):
    """A problem dvrdiff can name. ``str(e)`` is the one-line message the command prints;
    ``e.kind`` is ``"usage"``, ``"spec"``, ``"input"``, ``"output"``, ``"internal"`` or
    ``"size"`` and ``e.exit_code`` the exit code of the command line for it (2, 2, 3, 3, 4, 5)."""

    kind = "internal"
    exit_code = 4


class UsageError(Error, ValueError):
    """A bad argument: an unknown option value, a wrong array shape, a malformed assignment."""

    kind = "usage"
    exit_code = 2


class SpecError(Error, ValueError):
    """An invalid spec: unknown key, wrong type, value out of range, contradictory items."""

    kind = "spec"
    exit_code = 2


class InputError(Error, OSError):
    """An unreadable or invalid input file or volume (missing, truncated, malformed, NaN)."""

    kind = "input"
    exit_code = 3


class OutputError(Error, OSError):
    """An output that could not be written (nothing is left behind then)."""

    kind = "output"
    exit_code = 3


class InternalError(Error, RuntimeError):
    """A failure that should not happen: please report it."""

    kind = "internal"
    exit_code = 4


class SizeError(Error, ValueError):
    """Two inputs that must have one size do not: images or sample records of different sizes
    (the message names both)."""

    kind = "size"
    exit_code = 5
