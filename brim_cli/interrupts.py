"""Ctrl-C and SIGTERM that cannot be lost inside a CasADi call.

Python runs a signal handler between bytecodes; when that moment falls inside
the conversion of a CasADi call's arguments, CasADi's overload resolution
catches the KeyboardInterrupt and tries the next overload, so the interrupt is
lost and the run goes on. `handler` therefore also records the signal, and
loops that call CasADi (the simulator's state derivative) call
`raise_if_pending` after each call.
"""

from __future__ import annotations

from typing import Any

__all__ = ["handler", "pending", "raise_if_pending", "reset"]

_pending = False


def handler(signum: int, frame: Any) -> None:
    """Signal handler for SIGINT and SIGTERM: record, then raise KeyboardInterrupt."""
    global _pending
    _pending = True
    raise KeyboardInterrupt


def pending() -> bool:
    """Whether a signal arrived (an error raised after it may be its disguise: CasADi
    turns a KeyboardInterrupt inside its argument conversion into a SystemError)."""
    return _pending


def raise_if_pending() -> None:
    """Raise KeyboardInterrupt if a signal arrived that was not acted on."""
    if _pending:
        raise KeyboardInterrupt


def reset() -> None:
    """Forget a recorded signal (once it has been acted on)."""
    global _pending
    _pending = False
