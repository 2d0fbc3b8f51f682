"""Shared fixtures (the packaged arm, an isolated ROS graph) and the test tiers.

A test that starts a process or a ROS graph is marked ``process``, found from its source and the
sources of the fixtures and module helpers it uses (the ``graph`` fixture, ``subprocess``, a
launcher); ``./scripts/test --quick`` runs the others (``-m "not process"``).
"""

import inspect
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from ftc_ros.arm.model import RobotModel
from ftc_ros.arm.resources import default_urdf

#: What starts a process or a graph, in a test's source or a helper's it calls.
STARTS = re.compile(r"\bgraph\b|subprocess|Popen|GraphRunner|\bcli\(|experiment\(|run_loop\(|rclpy\.init|"
                    r"start_node\(")


def _source(obj) -> str:
    try:
        return inspect.getsource(obj)
    except (OSError, TypeError):
        return ""


def _helpers(module, source: str, seen: set[str]) -> list[str]:
    """The sources of the module's own functions that ``source`` calls, and of those they call."""
    out = []
    for name in set(re.findall(r"\b([A-Za-z_]\w*)\(", source)) - seen:
        fn = getattr(module, name, None)
        if inspect.isfunction(fn) and fn.__module__ == module.__name__:
            seen.add(name)
            text = _source(fn)
            out += [text, *_helpers(module, text, seen)]
    return out


def _starts_processes(item) -> bool:
    if "graph" in getattr(item, "fixturenames", ()):
        return True
    sources = [_source(getattr(item, "function", None))]
    for defs in item._fixtureinfo.name2fixturedefs.values():
        sources += [_source(d.func) for d in defs if d.baseid]   # the project's fixtures, not pytest's
    sources += _helpers(item.module, "\n".join(sources), set()) if getattr(item, "module", None) else []
    return any(STARTS.search(s) for s in sources)


def pytest_collection_modifyitems(config, items):
    for item in items:
        if _starts_processes(item):
            item.add_marker(pytest.mark.process)



@pytest.fixture(scope="session")
def arm() -> RobotModel:
    return RobotModel(default_urdf())


@pytest.fixture
def graph(tmp_path):
    """An isolated ROS graph (own ROS_DOMAIN_ID); its processes are stopped afterwards."""
    from rosgraph import Graph
    g = Graph(tmp_path)
    yield g
    g.close()


def _descendants(pid: int) -> list[int]:
    """Every live process below ``pid`` (from /proc), children before their own children."""
    parents: dict[int, list[int]] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                stat = open(f"/proc/{entry}/stat").read()
            except OSError:
                continue
            parents.setdefault(int(stat.rsplit(")", 1)[1].split()[1]), []).append(int(entry))
    found, todo = [], [pid]
    while todo:
        kids = parents.get(todo.pop(0), [])
        found += kids
        todo += kids
    return found


def _stacks(pids: list[int], limit: int = 8) -> str:
    """Every thread's stack (Python and native) of each process, by py-spy; "" without it."""
    spy = shutil.which("py-spy") or str(Path(sys.executable).with_name("py-spy"))
    if not Path(spy).exists():
        return ""
    dumps = []
    for pid in pids[:limit]:
        try:
            cmd = open(f"/proc/{pid}/cmdline").read().replace("\0", " ")[:300]
            res = subprocess.run([spy, "dump", "--native", "--pid", str(pid)], capture_output=True, text=True,
                                 timeout=30)
            dumps.append(f"--- {pid}: {cmd}\n{res.stdout}{res.stderr}")
        except (OSError, subprocess.TimeoutExpired) as exc:
            dumps.append(f"--- {pid}: {exc}")
    return "\n".join(dumps)


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item, call):
    """A failed test whose processes are still running (a hang: a timeout expired) gets their stacks in
    its report, so a failure seen once in a whole-suite run says where they were."""
    report = yield
    if report.failed and call.when == "call":
        text = _stacks(_descendants(os.getpid()))
        if text:
            report.sections.append(("stacks of the processes still running", text))
    return report
