"""Exception hierarchy. A refusal is an exception, never a normal reply (STYLE.md §9)."""


class MultibotError(Exception):
    """Base of every error this package raises on purpose."""


class ConfigError(MultibotError):
    """A data or configuration file is malformed; the message names the field."""


class RefusalError(MultibotError):
    """A command that the robots cannot or must not carry out. ``reason`` is for the operator."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


class ParseError(RefusalError):
    """The model's reply could not be read as task codes."""


class ValidationError(RefusalError):
    """Task codes that the competency library or a safety limit does not allow."""


class LLMError(MultibotError):
    """The language backend failed (unreachable, timed out, broken reply after retries)."""


class LLMTimeout(LLMError):
    """No reply within the timeout (Algorithm 1, line 14)."""


class SafetyError(RefusalError):
    """A robot-layer limit (geofence, altitude ceiling, speed) refused a command."""


class RobotLostError(RefusalError):
    """A robot that is not there: its link fell silent (watchdog) or never came up. Commands to
    it are refused with this reason; a running task fails with it."""
