"""The exceptions shoal raises.

Each message is the line the command line prints for the same mistake
(without its ``error:`` prefix), e.g. ``preset thesis: --set
simulation.dt_s: must be greater than 0, got 0``; its parts are attributes.
"""

from __future__ import annotations

from typing import Any, Dict, Optional

__all__ = [
    "ShoalError",
    "ScenarioError",
    "SweepError",
    "Diverged",
    "OutputError",
    "TooLarge",
    "InternalError",
]


class ShoalError(Exception):
    """The base of every exception shoal raises."""

    def __init__(self, message: str, **attrs: Any) -> None:
        super().__init__(message)
        self.message = message
        for k, v in attrs.items():
            setattr(self, k, v)

    def __str__(self) -> str:
        return self.message

    def __reduce__(self) -> Any:
        # Pickled with its attributes (a cluster's worker sends it back).
        attrs = {k: v for k, v in self.__dict__.items() if k != "message"}
        return (_rebuild, (type(self), self.message, attrs))


def _rebuild(cls: type, message: str, attrs: Dict[str, Any]) -> "ShoalError":
    return cls(message, **attrs)


class ScenarioError(ShoalError, ValueError):
    """A scenario that does not load or build, or another bad input.

    Attributes (None when the error has none): ``source`` (the file or
    ``preset NAME``), ``line`` (1-based, in that source), ``key`` (the dotted
    key), ``override_key`` (the key of the ``.set()`` that gave the value),
    ``reason`` (what is wrong, without place or key), ``detail`` (the problem
    as a sweep's ``error`` column has it).
    """

    source: Optional[str] = None
    line: Optional[int] = None
    key: Optional[str] = None
    override_key: Optional[str] = None
    reason: Optional[str] = None
    detail: Optional[str] = None


class SweepError(ShoalError, ValueError):
    """A sweep that cannot be made: a bad ``vary`` spec or value, a plan too
    large. ``key`` and ``value`` name the varied key and value at fault, when
    one is."""

    key: Optional[str] = None
    value: Optional[str] = None


class Diverged(ShoalError, ArithmeticError):
    """The simulation blew up: a state became NaN or infinite, or left its
    model's envelope.

    ``t_s`` is the time at the end of the step that blew up, ``vehicle`` the
    vehicle, ``breach`` what is wrong with its state, ``state`` the state
    (component name to value); ``detail`` the message without its source.
    """

    t_s: float = float("nan")
    vehicle: str = ""
    breach: str = ""
    state: Dict[str, float] = {}
    detail: Optional[str] = None


class OutputError(ShoalError, OSError):
    """A run directory that was not written: one shoal will not replace (it
    holds files shoal did not write), or a file system error. ``path`` is the
    file or directory. Nothing of the target was changed."""

    path: Optional[str] = None


class TooLarge(ShoalError, MemoryError):
    """A run refused before it started: the trace it would keep could pass
    the memory this process may take (the smallest of the memory available,
    the cgroup's ``memory.max`` and the address-space limit). ``need_bytes``
    is the estimate (the trace's table and its Arrow copy, if the run goes on
    to its time limit), ``room_bytes`` the memory left, ``limit`` what limits
    it. Record fewer steps (``every=N``), shorten the run, or keep no trace
    (``trace=False``)."""

    need_bytes: int = 0
    room_bytes: int = 0
    limit: str = ""


class InternalError(ShoalError, RuntimeError):
    """A bug in shoal (a panic in its Rust core), never bad input: please
    report it with the input that caused it."""
