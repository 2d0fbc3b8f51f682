"""Stopping on SIGINT/SIGTERM without a lock: a flag that a signal handler sets and a loop reads.

A Python signal handler runs in the main thread between two of its bytecodes, wherever that thread
is, including inside ``threading.Event.wait`` while it holds the event's (non-reentrant) lock: an
``Event.set`` in the handler then waits for that lock forever. Measured: a main thread looping on
``Event.wait(1e-5)`` hung in 1 of 100 runs when SIGINT set the event from its handler; the same loop on
:class:`StopFlag` hung in none of 200 (one-off scripts; test/test_signals.py keeps the second).
"""

from __future__ import annotations

import signal
import threading
import time

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class StopFlag:
    """Set by a signal handler (or any thread), read by a loop; waits sleep in slices of at most
    ``slice_s`` so a set flag is seen within that time, however the signal was delivered."""

    def __init__(self, slice_s: float = 0.1) -> None:
        self.stopped = False
        self.slice_s = slice_s

    def set(self, *_signal) -> None:
        """Stop (usable as a signal handler: it takes and ignores ``signum, frame``)."""
        self.stopped = True

    def is_set(self) -> bool:
        return self.stopped

    def wait(self, seconds: float) -> bool:
        """Sleep up to ``seconds``, returning early once the flag is set; returns the flag."""
        end = time.monotonic() + seconds
        while not self.stopped and (left := end - time.monotonic()) > 0:
            time.sleep(min(left, self.slice_s))
        return self.stopped


def stop_on_signals(flag: StopFlag | None = None) -> tuple[StopFlag, dict]:
    """SIGINT and SIGTERM set ``flag`` (a new one by default). Returns it and the handlers it replaced
    (for :func:`restore_signals`); outside the main thread, where Python refuses to install a handler,
    nothing is installed and the caller's handlers stay."""
    flag = flag or StopFlag()
    if threading.current_thread() is not threading.main_thread():
        return flag, {}
    return flag, {sig: signal.signal(sig, flag.set) for sig in STOP_SIGNALS}


def restore_signals(previous: dict) -> None:
    """Put back the handlers :func:`stop_on_signals` replaced."""
    for sig, handler in previous.items():
        signal.signal(sig, handler)
