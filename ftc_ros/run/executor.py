"""One executor for every batch of in-process runs: ``simulate`` of several laws, ``sweep``, studies,
ensembles and ``tune``'s scenario sets (no ROS).

:func:`execute` maps a picklable function over argument tuples in this process (``jobs`` <= 1), in a
local pool of forked processes, or on a Dask cluster (a ``distributed.Client``), yielding
``(index, result)`` as runs finish; :func:`execute_ordered` gives the results in input order. The
function is the same in all three, so the results are identical wherever they ran.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import Any


def execute(fn: Callable[..., Any], items: Iterable[tuple], jobs: int = 0, client=None) -> Iterator[tuple[int, Any]]:
    """``(i, fn(*items[i]))`` for every item, in completion order (see the module docstring)."""
    items = list(items)
    if client is not None:
        from distributed import as_completed as dask_completed
        futures = client.map(lambda i, args: (i, fn(*args)), range(len(items)), items, pure=False)
        for fut in dask_completed(futures):
            yield fut.result()
        return
    jobs = jobs or multiprocessing.cpu_count()
    if jobs <= 1 or len(items) <= 1:
        for i, args in enumerate(items):
            yield i, fn(*args)
        return
    with ProcessPoolExecutor(max_workers=min(jobs, len(items)), mp_context=multiprocessing.get_context("fork")) as pool:
        futures = {pool.submit(fn, *args): i for i, args in enumerate(items)}
        for fut in as_completed(futures):
            yield futures[fut], fut.result()


def execute_ordered(fn: Callable[..., Any], items: Iterable[tuple], jobs: int = 0, client=None,
                    on_done: Callable[[int], None] | None = None) -> list[Any]:
    """Every result, in the order of ``items``; ``on_done(i)`` as each finishes (progress)."""
    items = list(items)
    out: list[Any] = [None] * len(items)
    for i, result in execute(fn, items, jobs, client):
        out[i] = result
        if on_done is not None:
            on_done(i)
    return out
