"""The interpreter is released while the Rust side works: Python threads run analyses in
parallel, and other Python code runs meanwhile."""

import os
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

import chaingrasp

# The sampling check dominates: about 0.6 s per analysis of the stapler on the reference machine.
VERIFY = 10_000


def one(model):
    a = chaingrasp.analyze(model, verify=VERIFY)
    assert a.verification.violations == 0
    return a


def timed(f):
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


ONE_PROCESS = (
    "import chaingrasp; m = chaingrasp.load('models/stapler.urdf'); "
    f"chaingrasp.analyze(m, verify={VERIFY})"
)


def processes(n):
    """Wall time of n Python processes each running one analysis at once."""
    t = time.perf_counter()
    ps = [subprocess.Popen([sys.executable, "-c", ONE_PROCESS]) for _ in range(n)]
    assert all(p.wait() == 0 for p in ps)
    return time.perf_counter() - t


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs two cores")
def test_two_threads_take_about_the_time_of_one():
    """Two analyses on two threads take less than 1.6 times one. The machine is shared: when it
    cannot run even two separate processes side by side at that moment (they too take 1.6 times
    one or more), the threads must scale as well as the processes do; and the check is tried
    twice."""
    model = chaingrasp.load("models/stapler.urdf")
    one(model)  # warm up
    seen = []
    for attempt in range(2):
        single = min(timed(lambda: one(model)) for _ in range(2))

        def pair():
            with ThreadPoolExecutor(2) as pool:
                results = list(pool.map(one, [model, model]))
            assert results[1].quality == results[0].quality

        threads = timed(pair) / single
        if threads < 1.6:
            return
        procs = processes(2) / processes(1)
        seen.append((round(threads, 2), round(procs, 2)))
        if procs >= 1.6 and threads < 1.2 * procs:
            return
    pytest.fail(f"two threads took (threads, processes) {seen} times one analysis")


def test_python_runs_while_an_analysis_runs():
    """Even on one core: a Python thread makes progress during one analysis call."""
    model = chaingrasp.load("models/stapler.urdf")
    done = threading.Event()
    ticks = 0

    def count():
        nonlocal ticks
        while not done.is_set():
            ticks += 1
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    time.sleep(0.01)
    start = ticks
    one(model)
    during = ticks - start
    done.set()
    counter.join()
    # ~0.6 s of analysis leaves room for hundreds of 1 ms ticks; holding the GIL would allow none.
    assert during > 20, f"{during} ticks during the analysis"
