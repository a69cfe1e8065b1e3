"""Errors raised for bad input; each names the field or line at fault."""


class SimcoreInputError(ValueError):
    """Bad input to simcore. ``str(err)`` is one line naming the problem."""


class SpecError(SimcoreInputError):
    """A vehicle spec document is invalid; ``field`` is the dotted path of the offending key."""

    def __init__(self, field: str, message: str):
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}" if field else message)


class CycleError(SimcoreInputError):
    """A drive-cycle file is invalid; ``line`` is the 1-based line number at fault (0 if none)."""

    def __init__(self, message: str, line: int = 0, source: str = ""):
        self.line = line
        self.message = message
        where = f"{source}: " if source else ""
        if line:
            where += f"line {line}: "
        super().__init__(f"{where}{message}")
