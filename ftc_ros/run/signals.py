"""Stopping on SIGINT/SIGTERM without a lock: a flag that a signal handler sets and a loop reads.

A Python signal handler runs in the main thread between two of its bytecodes, wherever that thread
is, including inside ``threading.Event.wait`` while it holds the event's (non-reentrant) lock: an
``Event.set`` in the handler then waits for that lock forever. ``python scripts/stop_flag_race.py 200``
(a main thread looping on ``wait(0)`` until SIGINT's handler stops it): with an Event 119 of 200 runs
hung, with :class:`StopFlag` none.
"""

from __future__ import annotations

import os
import signal
import sys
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

    def wait(self, seconds: float) -> bool:
        """Sleep up to ``seconds``, returning early once the flag is set; returns the flag."""
        end = time.monotonic() + seconds
        while not self.stopped and (left := end - time.monotonic()) > 0:
            time.sleep(min(left, self.slice_s))
        return self.stopped


def stop_on_signals() -> tuple[StopFlag, dict]:
    """SIGINT and SIGTERM set a new flag. Returns it and the handlers it replaced (for
    :func:`restore_signals`); outside the main thread, where Python refuses to install a handler,
    nothing is installed and the caller's handlers stay."""
    flag = StopFlag()
    if threading.current_thread() is not threading.main_thread():
        return flag, {}
    return flag, {sig: signal.signal(sig, flag.set) for sig in STOP_SIGNALS}


def restore_signals(previous: dict) -> None:
    """Put back the handlers :func:`stop_on_signals` replaced."""
    for sig, handler in previous.items():
        signal.signal(sig, handler)


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP taken as Ctrl-C: the same clean stop (graphs stopped in order, bags finished,
    rows kept), and the exit code 128 + ``signum``."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


_RECEIVED: list[int] = []   # the stop signals the command's handlers took, in order


def interrupt_on_terminate() -> None:
    """In the main thread: SIGTERM and SIGHUP raise :class:`Terminated` where SIGINT raises
    KeyboardInterrupt, so ``timeout``, ``kill`` and a closed terminal stop a command as Ctrl-C does. The
    three are unblocked first: a blocked signal mask is inherited from whatever started the command (a
    thread of another program that blocks them), and a stop signal held pending forever is no stop.
    Each signal is also remembered, for :func:`raise_if_stopped`. A signal the command was started with
    ignored is left ignored, as Python leaves SIGINT: ``nohup`` ignores SIGHUP so that a long benchmark
    outlives its terminal, and a shell's background job ignores SIGINT."""
    if threading.current_thread() is not threading.main_thread():
        return
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM, signal.SIGHUP})

    def handler(signum, _frame):
        _RECEIVED.append(signum)
        raise KeyboardInterrupt if signum == signal.SIGINT else Terminated(signum)
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        current = signal.getsignal(sig)
        if current is not signal.SIG_IGN and (sig != signal.SIGINT or current is signal.default_int_handler):
            signal.signal(sig, handler)


def raise_if_stopped() -> None:
    """Raise the stop a signal asked for again, for the loops of long work to call (waiting on a graph, on a
    pool): the interrupt a handler raises is lost where it lands in a destructor or a callback (printed as
    "Exception ignored", and the work goes on), and a signal taken by another thread than the main one
    raises nothing until the main thread runs again. A command stops once, however it was asked."""
    if _RECEIVED:
        signum = _RECEIVED[-1]
        raise KeyboardInterrupt if signum == signal.SIGINT else Terminated(signum)


def exit_code(interrupt: KeyboardInterrupt) -> int:
    """128 + the signal's number: 130 for Ctrl-C, 143 for SIGTERM, 129 for SIGHUP."""
    return 128 + getattr(interrupt, "signum", signal.SIGINT)


PARENT_ENV = "FTC_ROS_PARENT"   # set by the launcher for its children: its pid


def die_with_parent() -> None:
    """A node started by an ftc_ros launcher (``FTC_ROS_PARENT`` in its environment) gets SIGTERM when
    the launcher dies, even by SIGKILL (Linux's parent-death signal), so no graph outlives its command;
    a launcher already gone by the time this runs means SIGTERM at once."""
    parent = os.environ.get(PARENT_ENV, "")
    if not parent.isdigit() or not sys.platform.startswith("linux"):
        return
    import ctypes
    pr_set_pdeathsig = 1
    ctypes.CDLL(None, use_errno=True).prctl(pr_set_pdeathsig, signal.SIGTERM, 0, 0, 0)
    if os.getppid() != int(parent):
        os.kill(os.getpid(), signal.SIGTERM)
