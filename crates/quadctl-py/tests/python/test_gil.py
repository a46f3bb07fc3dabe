"""The GIL is released while Rust runs: a Python thread keeps ticking during a run."""

import threading
import time

import quadctl


def test_a_python_thread_keeps_running_during_a_run():
    # Four laps of the circle: long enough to tell on a fast, idle machine.
    sc = quadctl.Scenario.load("circle").with_values({"duration_s": 160.0})
    ticks = []
    stop = threading.Event()

    def ticker():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    thread = threading.Thread(target=ticker)
    thread.start()
    try:
        time.sleep(0.05)
        t0 = time.perf_counter()
        run = quadctl.run(sc)
        t1 = time.perf_counter()
    finally:
        stop.set()
        thread.join()
    assert run.termination == {"kind": "completed"}
    elapsed = t1 - t0
    assert elapsed > 0.05, f"the run took {elapsed:.3f} s: too short to tell"
    inside = [t0] + [t for t in ticks if t0 < t < t1] + [t1]
    longest_gap = max(b - a for a, b in zip(inside, inside[1:]))
    # With the GIL held, the ticker would stop for the whole run (one gap = elapsed).
    assert longest_gap < 0.5 * elapsed, (
        f"the ticker stood still for {longest_gap:.3f} s of a {elapsed:.3f} s run"
    )
    assert len(inside) - 2 >= 10
