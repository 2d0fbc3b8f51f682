"""One way to start a graph: an isolated ROS 2 graph of node processes, as ``ros2 run`` starts them.

Used by ``ftc-ros experiment``, ``ftc-ros bench`` and the tests (``test/rosgraph.py``):

- **isolation**: a graph runs on a ``ROS_DOMAIN_ID`` no other participant uses. A
  :class:`DomainLease` holds two reservations of one domain: ROS's own, ``domain_coordinator``'s
  (a TCP port bound per domain, system-wide, which ``ament_cmake_test``, launch_testing and
  ``colcon test`` take too), and an exclusive ``flock`` on one file per domain (in
  :func:`lock_dir`) that names the holder's command, so a refusal can say who has it. Both are
  taken atomically and go with the process, even a killed one. A domain the user asked for
  (``ROS_DOMAIN_ID`` in the environment, ``--domain-id``) is used as given (its port taken when
  free), but is refused when another ftc_ros graph holds it. Discovery stays on this host
  (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``).
- **the ready handshake**: the recorder writes its ``ready_file`` once it sees the controller's
  and the trajectory's publishers, with the nodes it sees on the graph; only then does the plant
  start, and a ``/plant`` already there (or a second ``/controller``) stops the run before it
  begins, naming what was found.
- **child death**: every wait checks the children; one that ends before its time stops the
  run with its name, exit code and the end of its log (:class:`ChildFailed`).
- **clean stop**: SIGINT in order (plant first, the recorder last, with time to finish its
  bag), SIGKILL for what is left. A command's SIGTERM or SIGHUP is its Ctrl-C
  (:func:`~ftc_ros.run.signals.interrupt_on_terminate`), and every child has the parent-death
  signal set (:func:`~ftc_ros.run.signals.die_with_parent`): a SIGKILLed command leaves no node
  behind.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterable
from pathlib import Path

from ..nodes import NODES
from ..run.machine import cpu_busy, lockstep_cpus
from ..run.signals import PARENT_ENV, raise_if_stopped

#: Domains a reservation picks from: ``domain_coordinator``'s (1-100; 0 is every ROS user's
#: default), inside the ROS docs' safe range (no port clash with the host's ephemeral ports, 0-101).
DOMAINS = range(1, 101)
MAX_DOMAIN = 232   # the highest id Fast DDS maps to ports at all (a requested id may be up to it)
#: SIGINT order at the end of a run: the plant first (no new samples), the recorder last.
STOP_ORDER = ("plant", "link", "controller", "trajectory", "foxglove")


#: Nodes a graph has at most one of: two on one domain before the plant starts means another graph.
ONE_PER_GRAPH = ("/controller", "/trajectory", "/recorder", "/link", "/foxglove")


class ChildFailed(RuntimeError):
    """A node process of the graph ended before its time, or the graph cannot start."""


class DomainBusy(RuntimeError):
    """The requested ROS_DOMAIN_ID is held by another ftc_ros graph, or none is free."""


def lock_dir() -> Path:
    """Where the per-domain lock files live (``FTC_ROS_LOCK_DIR``, else the temp dir, per user)."""
    base = os.environ.get("FTC_ROS_LOCK_DIR") or Path(tempfile.gettempdir()) / f"ftc_ros-domains-{os.getuid()}"
    path = Path(base)
    path.mkdir(parents=True, exist_ok=True)
    return path


class DomainLease:
    """One ROS_DOMAIN_ID held by this process until :meth:`release` (or the process ends)."""

    def __init__(self, domain: int, fd: int | None, requested: bool, port: contextlib.ExitStack | None = None):
        self.domain, self.fd, self.requested, self.port = domain, fd, requested, port

    @classmethod
    def reserve(cls, requested: int | None = None) -> DomainLease:
        """Take ``requested`` (refused when another ftc_ros graph holds it), or the first domain of
        :data:`DOMAINS` from a random start that is free for ROS's ``domain_coordinator`` and ours."""
        if requested is not None:
            if not 0 <= requested <= MAX_DOMAIN:
                raise DomainBusy(f"ROS_DOMAIN_ID {requested} is out of range (0-{MAX_DOMAIN}; the safe range is 0-101)")
            lease = cls._try(requested, True)
            if lease is None:
                raise DomainBusy(f"ROS_DOMAIN_ID {requested} is in use by another ftc_ros graph "
                                 f"({_holder(requested)}); unset ROS_DOMAIN_ID (or drop --domain-id) to get a free "
                                 "one")
            return lease
        start = random.SystemRandom().randrange(len(DOMAINS))
        for i in range(len(DOMAINS)):
            lease = cls._try(DOMAINS[(start + i) % len(DOMAINS)], False)
            if lease is not None:
                return lease
        raise DomainBusy(f"every ROS_DOMAIN_ID in {DOMAINS.start}-{DOMAINS.stop - 1} is held, by an ftc_ros graph "
                         f"(lock files in {lock_dir()}) or through domain_coordinator by another ROS test")

    @classmethod
    def _try(cls, domain: int, requested: bool) -> DomainLease | None:
        """Both reservations of ``domain``, or None (and neither) when one is taken; a requested
        domain needs only ours (the user chose it knowingly)."""
        port = coordinator_port(domain)
        if port is None and not requested:
            return None
        path = lock_dir() / f"domain-{domain}.lock"
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            if port is not None:
                port.close()
            return None
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()} {' '.join(sys.argv)[:200]}\n".encode())
        return cls(domain, fd, requested, port)

    @classmethod
    def held(cls, domain: int) -> DomainLease:
        """A domain its caller already holds (or chose knowingly): nothing to take or release."""
        return cls(domain, None, True)

    def release(self) -> None:
        """Give the domain back (the lock file is unlocked, the port closed; the process exiting does it too)."""
        if self.fd is not None:
            os.close(self.fd)   # closing the descriptor drops the flock
            self.fd = None
        if self.port is not None:
            self.port.close()
            self.port = None

    def __repr__(self) -> str:
        return f"DomainLease({self.domain}{', requested' if self.requested else ''})"


def coordinator_port(domain: int) -> contextlib.ExitStack | None:
    """``domain`` reserved the way ROS's tests reserve one (``domain_coordinator``: a port bound per
    domain, system-wide, for every user), held until the returned stack is closed; None when another
    process holds it. Without the package (not a wheel of the core), ours alone decides."""
    try:
        import domain_coordinator
    except ImportError:
        return contextlib.ExitStack()
    if not DOMAINS.start <= domain < DOMAINS.stop:   # outside its range: not its to coordinate
        return contextlib.ExitStack()
    stack = contextlib.ExitStack()
    try:
        stack.enter_context(domain_coordinator.domain_id(selector=lambda: domain))
    except RuntimeError:   # its "Failed to get a unique ROS domain ID": the port is bound elsewhere
        return None
    return stack


def _holder(domain: int) -> str:
    try:
        text = (lock_dir() / f"domain-{domain}.lock").read_text().strip()
    except OSError:
        return "unknown process"
    return f"pid {text}" if text else "unknown process"


def requested_domain(flag: int | None = None, environ: dict[str, str] | None = None) -> int | None:
    """The domain the user asked for: ``--domain-id``, else ``ROS_DOMAIN_ID`` when set, else None."""
    if flag is not None:
        return flag
    value = (os.environ if environ is None else environ).get("ROS_DOMAIN_ID", "").strip()
    if not value:
        return None
    try:
        return int(value)
    except ValueError:
        raise DomainBusy(f"ROS_DOMAIN_ID={value!r} is not an integer") from None


def graph_env(domain_id: int, extra: dict[str, str] | None = None) -> dict[str, str]:
    """Environment of an isolated graph: its own ROS_DOMAIN_ID, discovery on this host only."""
    env = dict(os.environ)
    env.update({"ROS_DOMAIN_ID": str(domain_id), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
                "PYTHONUNBUFFERED": "1"})
    env.update(extra or {})
    return env


def start_node(name: str, args: list[str], env: dict[str, str], log: Path | None = None) -> subprocess.Popen:
    """``ros2 run ftc_ros <name> --ros-args ...`` (run as ``python -m``; same code, same pid after re-exec)."""
    cmd = [sys.executable, "-m", NODES[name], "--ros-args", *args]
    env = {**env, PARENT_ENV: str(os.getpid())}   # the child dies with this process, even a SIGKILLed one
    if log is None:
        return subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT,
                                start_new_session=True)
    with open(log, "w") as out:   # the child keeps its own copy of the descriptor
        return subprocess.Popen(cmd, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True)


def stop(procs: Iterable[subprocess.Popen], timeout: float = 5.0) -> None:
    """SIGINT each (a clean rclpy shutdown), then SIGKILL what is left after ``timeout``."""
    procs = list(procs)
    for p in procs:
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
    deadline = time.monotonic() + timeout
    for p in procs:
        try:
            p.wait(max(0.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def tail(path: Path, lines: int = 15) -> str:
    """The last ``lines`` lines of a log ("" when there is none)."""
    return "\n".join(path.read_text(errors="replace").splitlines()[-lines:]) if path.exists() else ""


def read_json(path: Path) -> dict | None:
    """A JSON file a node writes atomically (the plant's ``summary_file``), None while there is none."""
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def read_ready_file(path: Path) -> tuple[dict[str, int], list[str], dict[str, list[str]]]:
    """The recorder's ``ready_file``: publishers per ready topic (``TOPIC COUNT`` lines), the nodes it
    saw on the graph (``node NAME``) and who published the plant's topics (``node NAME publishes TOPIC``)."""
    topics, nodes, publishers = {}, [], {}
    for line in path.read_text().splitlines():
        key, _, value = line.partition(" ")
        if key == "node":
            name, _, topic = value.partition(" publishes ")
            if topic:
                publishers.setdefault(topic, []).append(name)
            else:
                nodes.append(name)
        elif key:
            topics[key] = int(value or 0)
    return topics, nodes, publishers


def foreign_before_plant(nodes: list[str], publishers: dict[str, list[str]]) -> list[str]:
    """The one rule, for the recorder's ready file and the probe alike: before our plant starts, a
    ``/plant``, any publisher of /joint_states or /clock, a second ``/controller``, ``/trajectory``,
    ``/recorder`` (:data:`ONE_PER_GRAPH`), or a second publisher of /joint_commands belong to another graph
    (or are orphans of an earlier run)."""
    found = [n for n in nodes if n == "/plant"]
    found += [f"{p} (publishes {t})" for t in ("/joint_states", "/clock") for p in publishers.get(t, [])]
    for name in ONE_PER_GRAPH:   # a second one: another graph's, or an orphan of an earlier run
        twins = [n for n in nodes if n == name]
        found += twins if len(twins) > 1 else []
    commands = publishers.get("/joint_commands", [])
    found += [f"{p} (publishes /joint_commands)" for p in commands] if len(commands) > 1 else []
    return found


class GraphRunner:
    """The node processes of one isolated graph, by role; see the module docstring.

    ``out`` holds each role's log (``<role>.log``). With no ``lease`` the runner reserves a domain
    and releases it on :meth:`close`.
    """

    def __init__(self, out: Path, lease: DomainLease | None = None, extra_env: dict[str, str] | None = None,
                 label: str = "run"):
        self.out, self.label = Path(out), label
        self.out.mkdir(parents=True, exist_ok=True)
        self.owns_lease = lease is None
        self.lease = lease or DomainLease.reserve()
        self.env = graph_env(self.lease.domain, extra_env)
        self.procs: dict[str, subprocess.Popen] = {}
        self.logs: dict[str, Path] = {}
        self.pinned: tuple[int, int] | None = None   # start_run(pin=True): (the loop's CPU, the recorder's)

    @property
    def domain(self) -> int:
        return self.lease.domain

    def start(self, role: str, node: str, args: Iterable[str] = (), log: Path | None = None) -> subprocess.Popen:
        """Start ``node`` as ``role`` (a role is unique in the graph; its log is ``<out>/<role>.log``)."""
        if role in self.procs and self.procs[role].poll() is None:
            raise ValueError(f"a {role} is running in this graph already")
        self.logs[role] = Path(log) if log else self.out / f"{role}.log"
        self.procs[role] = start_node(node, list(args), self.env, self.logs[role])
        return self.procs[role]

    def tail(self, role: str, lines: int = 15) -> str:
        """The last lines of a child's log (for the error that names it)."""
        return tail(self.logs[role], lines)

    def check_children(self, may_finish: Iterable[str] = ()) -> None:
        """Raise :class:`ChildFailed` for a child that has ended (``may_finish``: roles that may end
        with code 0)."""
        may_finish = {*may_finish, "probe"}   # the probe ends by itself
        for role, p in self.procs.items():
            rc = p.poll()
            if rc is None or (rc == 0 and role in may_finish):
                continue
            raise ChildFailed(f"the {role} ({_node_of(p)}) of the {self.label} died (exit code {rc}); its log "
                              f"{self.logs[role]} ends:\n{self.tail(role)}")

    def wait_until(self, predicate: Callable[[], bool], timeout: float, what: str, may_finish: Iterable[str] = (),
                   period: float = 0.05, progress: Callable[[], None] | None = None) -> None:
        """Until ``predicate()``; a child that dies meanwhile, or ``timeout`` wall seconds, stop the run."""
        deadline = time.monotonic() + timeout
        while not predicate():
            raise_if_stopped()   # a Ctrl-C whose interrupt was lost on the way stops the wait all the same
            self.check_children(may_finish)
            if time.monotonic() > deadline:
                raise ChildFailed(f"the {self.label}: timed out after {timeout:g} s waiting for {what}")
            if progress is not None:
                progress()
            time.sleep(period)

    def start_run(self, law: str, common: list[str] = (), plant: list[str] = (), controller: list[str] = (),
                  trajectory: list[str] = (), recorder: list[str] | None = None, observers: int = 0,
                  ready_timeout: float = 60.0, probe: float = 0.0, pin: bool = False) -> subprocess.Popen:
        """Recorder (when ``recorder`` is a list of its arguments), trajectory and controller; then,
        once the recorder sees them (the ready handshake) and no foreign plant or controller is on
        the graph, the plant, which waits for its subscribers (controller, recorder and
        ``observers`` more) before its first state. With ``probe`` > 0, a look at the domain of that
        many seconds (:mod:`ftc_ros.cli.probe`) runs beside the start and must find no other graph.
        With ``pin``, the ping-pong (plant, controller, trajectory) runs on the least busy CPU and the
        recorder on the next (``cpu_affinity``, :func:`~ftc_ros.run.machine.lockstep_cpus`; ``self.pinned``
        says where, None when this machine leaves nothing to choose). Returns the plant's process."""
        sim = ["-p", "use_sim_time:=true"]
        self.pinned = lockstep_cpus(os.sched_getaffinity(0), cpu_busy()) if pin else None
        if self.pinned is not None:
            loop = ["-p", f"cpu_affinity:=[{self.pinned[0]}]"]
            common, recorder = [*common, *loop], None if recorder is None else [
                *recorder, "-p", f"cpu_affinity:=[{self.pinned[1]}]"]
        seen = self.out / "probe.json"
        if probe > 0:
            seen.unlink(missing_ok=True)
            with open(self.out / "probe.log", "w") as log:
                self.procs["probe"] = subprocess.Popen([sys.executable, "-m", "ftc_ros.cli.probe", str(probe),
                                                        str(seen)], env=self.env, stdout=log, stderr=log,
                                                       start_new_session=True)
            self.logs["probe"] = self.out / "probe.log"
        ready = self.out / "recorder.ready"
        if recorder is not None:
            ready.unlink(missing_ok=True)
            self.start("recorder", "recorder_node", [*recorder, *sim, "-p", f"ready_file:={ready}", "-p",
                                                     "ready_topics:=[/joint_commands, /reference]",
                                                     "-p", "stop_when_done:=false"])   # stopped in order, last
        self.start("trajectory", "trajectory_node", [*common, *sim, *trajectory])
        self.start("controller", "controller_node", [*common, *sim, "-p", f"control_law:={law}", *controller])
        if recorder is not None:
            self.wait_until(ready.exists, ready_timeout, "the recorder to see the controller and the trajectory")
            _, nodes, publishers = read_ready_file(ready)
            self.refuse_foreign("the recorder sees", nodes, publishers)
        if probe > 0:
            self.wait_until(seen.exists, probe + 60, "the look at the domain", may_finish=("probe",))
            found = json.loads(seen.read_text())
            self.refuse_foreign("a look at the domain found", found["nodes"], found["publishers"])
        subscribers = 1 + (recorder is not None) + observers
        return self.start("plant", "plant_node", [*common, "-p", f"wait_for_subscribers:={subscribers}", *plant])

    def refuse_foreign(self, who: str, nodes: list[str], publishers: dict[str, list[str]]) -> None:
        """:class:`ChildFailed`, naming them, when another graph is on the domain (:func:`foreign_before_plant`)."""
        foreign = foreign_before_plant(nodes, publishers)
        if foreign:
            raise ChildFailed(f"ROS_DOMAIN_ID {self.domain} has another graph on it: {who} "
                              f"{', '.join(sorted(set(foreign)))} before our plant started (nodes: "
                              f"{', '.join(nodes)}); stop it, or use another ROS_DOMAIN_ID")

    def wait_plant(self, summary_file: Path, duration: float, timeout: float, show: bool = False,
                   on_tick: Callable[[], None] | None = None) -> dict:
        """Until the plant has run ``duration`` of sim time and exited; returns its run summary.
        With ``show``, a progress line on stderr (sim time, real-time factor, a hold's reason);
        ``on_tick`` is called every 0.2 s meanwhile."""
        start, shown = time.monotonic(), [None]

        def progress() -> None:
            if on_tick is not None:
                on_tick()
            summary = read_json(summary_file) or {}
            t = summary.get("time")
            if show and t is not None and int(t) != shown[0]:
                shown[0] = int(t)
                held = f", held: {summary['hold_reason']}" if summary.get("state") == "held" else ""
                print(f"\r  {self.label}: t = {t:5.1f}/{duration:g} s ({t / max(1e-9, time.monotonic() - start):.2f}x "
                      f"real time){held}", end="", file=sys.stderr, flush=True)
        self.wait_until(lambda: self.procs["plant"].poll() == 0, timeout, f"the plant to run {duration:g} s",
                        may_finish=("plant",), period=0.2, progress=progress)
        if show:
            print(f"\r  {self.label}: {duration:g}/{duration:g} s of sim time done{' ' * 20}", file=sys.stderr)
        summary = read_json(summary_file)
        if not summary or summary.get("state") != "done":
            raise ChildFailed(f"the plant of the {self.label} did not finish its run:\n{self.tail('plant')}")
        return summary

    def stop(self, roles: Iterable[str] | None = None, recorder_timeout: float = 30.0) -> None:
        """SIGINT in :data:`STOP_ORDER`, the recorder last (it finishes its bag); SIGKILL what is left."""
        roles = list(self.procs) if roles is None else list(roles)
        first = [r for r in STOP_ORDER if r in roles] + [r for r in roles if r not in STOP_ORDER and r != "recorder"]
        stop([self.procs[r] for r in first])
        if "recorder" in roles:
            stop([self.procs["recorder"]], timeout=recorder_timeout)

    def close(self) -> None:
        """Stop every child; release the domain when this runner reserved it."""
        try:
            self.stop()
        finally:
            if self.owns_lease:
                self.lease.release()

    def __enter__(self) -> GraphRunner:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def _node_of(p: subprocess.Popen) -> str:
    args = p.args if isinstance(p.args, list) else []
    return args[2].rsplit(".", 1)[-1] if len(args) > 2 else "node"
