"""One executor for every batch of in-process runs: ``simulate`` of several laws, ``sweep``, studies,
ensembles and ``tune``'s scenario sets (no ROS).

:func:`execute` maps a picklable function over argument tuples in this process (``jobs`` <= 1), in a
local pool of forked processes, or on a Dask cluster (a ``distributed.Client``), yielding
``(index, result)`` as runs finish. The function is the same in all three, so the results are
identical wherever they ran.

Stopping early (Ctrl-C, an error, or a caller that stops iterating) stops the work: the runs not
started are cancelled and the pool's workers, which ignore SIGINT themselves (the terminal sends it
to the whole process group; the parent decides), are terminated; on Dask the futures are cancelled.
What the caller already took is its own (the study tables are written batch by batch).
"""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Any

from .signals import raise_if_stopped


def execute(fn: Callable[..., Any], items: Iterable[tuple], jobs: int = 0, client=None) -> Iterator[tuple[int, Any]]:
    """``(i, fn(*items[i]))`` for every item, in completion order (see the module docstring)."""
    items = list(items)
    if client is not None:
        from distributed import as_completed as dask_completed
        futures = client.map(lambda i, args: (i, fn(*args)), range(len(items)), items, pure=False)
        try:
            for fut in dask_completed(futures):
                yield fut.result()
        except BaseException:   # Ctrl-C, an error, or the caller stopped: no more work on the cluster
            client.cancel(futures)
            raise
        return
    jobs = jobs or multiprocessing.cpu_count()
    if jobs <= 1 or len(items) <= 1:
        for i, args in enumerate(items):
            raise_if_stopped()
            yield i, fn(*args)
        return
    pool = ProcessPoolExecutor(max_workers=min(jobs, len(items)), mp_context=multiprocessing.get_context("fork"),
                               initializer=_ignore_sigint)
    try:
        futures = {pool.submit(fn, *args): i for i, args in enumerate(items)}
        for fut in _completed(futures):
            yield futures[fut], fut.result()
    except BaseException:   # the pool's own exit would run every queued item first
        _stop_pool(pool)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _completed(futures: Iterable[Future], poll_s: float = 0.2) -> Iterator[Future]:
    """The futures as they finish, like ``as_completed``, waking every ``poll_s`` seconds to take a stop
    signal (:func:`~ftc_ros.run.signals.raise_if_stopped`): an untimed wait would sleep through a signal
    another thread took, and keep the rows coming after an interrupt that was lost."""
    pending = set(futures)
    while pending:
        done, pending = wait(pending, timeout=poll_s, return_when=FIRST_COMPLETED)
        yield from done
        raise_if_stopped()


def _ignore_sigint() -> None:
    """A worker leaves Ctrl-C to the parent, which stops the pool (:func:`_stop_pool`)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for sig in (signal.SIGTERM, signal.SIGHUP):   # the parent's Ctrl-C-like handlers are not a worker's:
        signal.signal(sig, signal.SIG_DFL)       # the parent terminates it, quietly


def _stop_pool(pool: ProcessPoolExecutor) -> None:
    """Cancel what has not started and terminate the workers (the runs in progress are dropped).
    ``_processes`` is the executor's own table of its workers (CPython 3.8-3.13; 3.14 adds
    ``terminate_workers``)."""
    terminate = getattr(pool, "terminate_workers", None)
    if terminate is not None:
        terminate()
        return
    workers = list((getattr(pool, "_processes", None) or {}).values())   # shutdown() forgets them
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in workers:
        proc.terminate()
