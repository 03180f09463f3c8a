"""Threads plan in parallel: the GIL is released while planning, results do not change."""

from __future__ import annotations

import threading
import time

import boustro
from conftest import random_grid


def test_two_threads_plan_the_same_as_one():
    grids = [random_grid(200, 200, 0.2, seed) for seed in (1, 2)]
    one = [boustro.plan(g, start=boustro.start_in_largest_area(g)).to_json() for g in grids]
    results = [None, None]
    errors = []

    def work(k):
        try:
            g = grids[k]
            results[k] = boustro.plan(g, start=boustro.start_in_largest_area(g)).to_json()
        except Exception as e:  # reported below, so a failure names its cause
            errors.append(e)

    threads = [threading.Thread(target=work, args=(k,)) for k in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert results == one
    # and both threads on one shared Map
    m = boustro.Map.from_array(grids[0])
    both = [None, None]
    ts = [threading.Thread(target=lambda k=k: both.__setitem__(k, boustro.plan(m, start=boustro.start_in_largest_area(m)).to_json()))
          for k in (0, 1)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert both == [one[0], one[0]]


def test_the_gil_is_released_while_planning():
    """While one thread plans, another runs Python code: with the GIL held it could not
    run at all between the plan's start and end."""
    g = random_grid(300, 300, 0.2, 7)
    start = boustro.start_in_largest_area(g)
    span = {}
    begun = threading.Event()

    def work():
        begun.set()
        t0 = time.perf_counter()
        boustro.plan(g, start=start)
        span["plan"] = (t0, time.perf_counter())

    t = threading.Thread(target=work)
    t.start()
    begun.wait()
    ticks = []
    while t.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    t.join()
    t0, t1 = span["plan"]
    assert t1 - t0 > 0.05, "the plan was too quick to tell"
    # ticks strictly inside the plan, away from its ends
    inside = [x for x in ticks if t0 + 0.01 < x < t1 - 0.01]
    assert len(inside) >= 5, (len(inside), t1 - t0)
