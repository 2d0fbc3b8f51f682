"""ftc_ros/run/signals.py's figures: how often a main thread stopping on SIGINT hangs, with the handler
setting a ``threading.Event`` against setting the lock-free :class:`~ftc_ros.run.signals.StopFlag`.

Usage: python scripts/stop_flag_race.py [RUNS]   (default 100 of each)

Each run is a child process whose main thread loops on ``wait(0)`` of the one or the other until its
handler has stopped it; the child gets SIGINT a few ms after it is ready and has 3 s to exit, else it
counts as hung (and is killed). With an Event, the handler's ``set`` waits forever for the lock that the
interrupted ``Event.wait`` holds, when the signal lands in the bytecodes where it holds it: most of a
``wait(0)``, a few bytecodes of a longer wait (the same loop on ``wait(1e-5)``: 1 of 100, then 0 of 200).
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time

CHILD = {
    "threading.Event": ("import signal, threading\nstop = threading.Event()\n"
                        "signal.signal(signal.SIGINT, lambda *_: stop.set())\nprint('ready', flush=True)\n"
                        "while not stop.is_set():\n    stop.wait(0)\n"),
    "StopFlag": ("import signal\nfrom ftc_ros.run.signals import StopFlag\nstop = StopFlag()\n"
                 "signal.signal(signal.SIGINT, stop.set)\nprint('ready', flush=True)\n"
                 "while not stop.stopped:\n    stop.wait(0)\n"),
}


def hangs(code: str, runs: int) -> int:
    """How many of ``runs`` children running ``code`` did not exit within 3 s of SIGINT."""
    hung = 0
    for i in range(runs):
        child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
        child.stdout.readline()
        time.sleep(0.05 + (i % 7) * 0.003)   # land the signal at different moments of the loop
        child.send_signal(signal.SIGINT)
        try:
            child.wait(timeout=3)
        except subprocess.TimeoutExpired:
            hung += 1
            child.kill()
            child.wait()
    return hung


def main(argv: list[str]) -> int:
    runs = int(argv[0]) if argv else 100
    for name, code in CHILD.items():
        print(f"{name}: {hangs(code, runs)} of {runs} hung after SIGINT", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
