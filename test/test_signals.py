"""The stop flag that SIGINT/SIGTERM set in the nodes and ``ftc-ros play`` (ftc_ros.run.signals)."""

import os
import signal
import subprocess
import sys
import threading

from rosgraph import from_a_terminal

from ftc_ros.run import signals
from ftc_ros.run.signals import StopFlag, restore_signals, stop_on_signals


def test_a_signal_inside_the_wait_sets_the_flag_and_ends_the_wait(monkeypatch):
    """The handler runs where the main thread is: here inside the wait's own sleep. A
    ``threading.Event`` set there deadlocks when the wait holds the event's lock; the flag has none."""
    before = signal.getsignal(signal.SIGINT)   # the default one, or SIG_IGN under a shell's background job
    flag, previous = stop_on_signals()
    sleeps = []

    def sleep_and_signal(seconds):
        sleeps.append(seconds)
        signal.raise_signal(signal.SIGINT)   # the handler runs before raise_signal returns
    monkeypatch.setattr(signals.time, "sleep", sleep_and_signal)
    try:
        assert flag.wait(60.0) is True and flag.stopped
        assert sleeps == [0.1]   # one slice, then the flag ended the wait
    finally:
        restore_signals(previous)
    assert signal.getsignal(signal.SIGINT) is before   # the caller's handler is back


def test_outside_the_main_thread_the_callers_handlers_stay():
    before = signal.getsignal(signal.SIGTERM)
    got = []
    worker = threading.Thread(target=lambda: got.append(stop_on_signals()))
    worker.start()
    worker.join()
    flag, previous = got[0]
    assert previous == {} and signal.getsignal(signal.SIGTERM) is before and not flag.stopped


def test_a_process_waiting_on_the_flag_stops_on_each_signal():
    code = ("import sys\nfrom ftc_ros.run.signals import stop_on_signals\nflag, _ = stop_on_signals()\n"
            "print('ready', flush=True)\nwhile not flag.wait(1e-5): pass\nprint('stopped', flush=True)\n")
    for sig in (signal.SIGINT, signal.SIGTERM):
        proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True,
                                env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
        assert proc.stdout.readline() == "ready\n"
        proc.send_signal(sig)
        out, _ = proc.communicate(timeout=30)
        assert out == "stopped\n" and proc.returncode == 0


def test_the_flag_is_usable_as_a_handler_and_from_any_thread():
    flag = StopFlag(slice_s=0.01)
    assert flag.wait(0.0) is False
    threading.Timer(0.0, flag.set).start()
    assert flag.wait(60.0) is True and flag.stopped
    flag2 = StopFlag()
    flag2.set(signal.SIGINT, None)
    assert flag2.stopped


LOST_INTERRUPT = """
import os, signal, sys, time
from ftc_ros.run.executor import execute
from ftc_ros.run.signals import interrupt_on_terminate
interrupt_on_terminate()
class Eats:
    def __del__(self):   # an interrupt raised in a destructor is printed and dropped by Python
        os.kill(os.getpid(), signal.{sig})
        time.sleep(0.2)
Eats()
print("lost", flush=True)
for i, _ in execute(time.sleep, [(0.3,)] * 20, jobs={jobs}):
    print("row", i, flush=True)
"""


def _lost_interrupt(sig: str, jobs: int) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", LOST_INTERRUPT.format(sig=sig, jobs=jobs)], capture_output=True,
                          text=True, timeout=120, preexec_fn=from_a_terminal)


def test_a_stop_whose_interrupt_a_destructor_dropped_still_stops_the_work():
    """Ctrl-C (or SIGTERM) landing in a destructor: Python prints the interrupt and drops it; the command's
    work (here a pool of 20 runs, and one process alone) stops at its next look all the same."""
    for sig, jobs in (("SIGINT", 2), ("SIGTERM", 1)):
        done = _lost_interrupt(sig, jobs)
        assert "Exception ignored" in done.stderr and done.stdout.startswith("lost"), done.stderr
        assert done.returncode != 0 and done.stdout.count("row") == 0, (sig, done.stdout, done.stderr[-500:])
        assert ("KeyboardInterrupt" if sig == "SIGINT" else "Terminated: SIGTERM") in done.stderr.splitlines()[-1]


HANDLERS = ("import signal\nfrom ftc_ros.run.signals import interrupt_on_terminate\ninterrupt_on_terminate()\n"
            "print(*(signal.getsignal(s) is signal.SIG_IGN for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)))")


def test_a_command_started_with_a_signal_ignored_keeps_ignoring_it():
    """``nohup ftc-ros benchmark ... &`` outlives its terminal: SIGHUP (and a background job's SIGINT) that
    the command was started with ignored stay ignored; from a terminal the three stop it."""
    def ignored(preexec) -> list[str]:
        return subprocess.run([sys.executable, "-c", HANDLERS], capture_output=True, text=True, timeout=60,
                              preexec_fn=preexec, check=True).stdout.split()

    def nohup_in_the_background() -> None:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGHUP, signal.SIG_IGN)
    assert ignored(nohup_in_the_background) == ["True", "False", "True"]
    assert ignored(from_a_terminal) == ["False", "False", "False"]
