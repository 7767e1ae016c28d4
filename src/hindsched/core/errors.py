"""The exceptions hindsched raises on purpose.

Every error a user can cause derives from :class:`HindschedError`; the CLI turns
one into a single line on stderr and exit status 2. Any other exception is a bug.
"""

from __future__ import annotations

__all__ = [
    "ConfigError",
    "HindschedError",
    "InputError",
    "InvalidActionError",
    "PluginError",
    "ProblemError",
    "SolverUnavailableError",
]


class HindschedError(Exception):
    """Base class of all errors hindsched reports to its user."""


class InputError(HindschedError):
    """A file could not be read or parsed (missing, malformed, wrong format)."""


class ProblemError(InputError):
    """A problem description is inconsistent (unknown task, bad duration, ...)."""


class ConfigError(InputError):
    """A run or experiment configuration is invalid."""


class PluginError(HindschedError):
    """A plugin name is unknown or registered twice, or a plugin is broken."""


class SolverUnavailableError(PluginError):
    """A solver plugin's backend is not installed."""


class InvalidActionError(HindschedError):
    """A policy proposed an action the current state does not allow."""
