"""Speed of the Python package (a measurement, not a test; docs/python.md §4).

    python crates/quadctl-py/bench/speed.py run [REPEATS]
        quadctl.run on the circle (trace copied into numpy included) against what `quadctl run`
        computes before it writes its files (build, run, metrics), timed in the same process
        and interleaved: CPU time and wall time, medians.

    python crates/quadctl-py/bench/speed.py controller [REPEATS]
        The cost of one call of a Python controller (docs/python.md §3): a 4 s circle (4000
        updates) flown by a controller that returns a constant command, and by one that also
        reads three arrays of the measurement and the reference, against the same run with
        the Rust cascade; wall time per update, medians.

    python crates/quadctl-py/bench/speed.py ray [DRAWS]
        Campaign.run_ray on a local 2-CPU Ray against Campaign.run(jobs=2), runs/s, on a
        campaign of DRAWS (default 10000) draws of a 1 s circle with one controller.
"""

import os
import statistics
import sys
import tempfile
import time

import quadctl
from quadctl import _quadctl


def speed_run(repeats):
    sc = quadctl.Scenario.load("circle")
    quadctl.run(sc)
    _quadctl._time_simulation(sc)
    rust_cpu, py_cpu, rust_wall, py_wall = [], [], [], []
    for _ in range(repeats):
        c, w = time.process_time(), time.perf_counter()
        _quadctl._time_simulation(sc)
        rust_cpu.append(time.process_time() - c)
        rust_wall.append(time.perf_counter() - w)
        c, w = time.process_time(), time.perf_counter()
        run = quadctl.run(sc)
        py_cpu.append(time.process_time() - c)
        py_wall.append(time.perf_counter() - w)
        del run
    m = statistics.median
    print(f"circle, {repeats} interleaved repeats, medians")
    print(f"  CLI's simulation (Rust):   cpu {1e3 * m(rust_cpu):7.2f} ms   wall {1e3 * m(rust_wall):7.2f} ms")
    print(f"  quadctl.run (with numpy):  cpu {1e3 * m(py_cpu):7.2f} ms   wall {1e3 * m(py_wall):7.2f} ms")
    print(f"  ratio: cpu {m(py_cpu) / m(rust_cpu):.3f}   wall {m(py_wall) / m(rust_wall):.3f}")


class Constant:
    """The least a controller can do: return a command built once."""

    command = {"thrust": 0.74 * 9.81, "torque": (0.0, 0.0, 0.0)}

    def update(self, t, m, r):
        return self.command


class Reads(Constant):
    """Reads what a real law reads: three arrays."""

    def update(self, t, m, r):
        m.position, m.velocity, r.position
        return self.command


def speed_controller(repeats):
    sc = quadctl.Scenario.load("circle").with_values({"duration_s": 4.0})
    n = 4000
    times = {"Rust cascade": [], "Python, constant": [], "Python, reads 3 arrays": []}
    for _ in range(repeats):
        for name, c in [("Rust cascade", None), ("Python, constant", Constant()),
                        ("Python, reads 3 arrays", Reads())]:
            t = time.perf_counter()
            quadctl.run(sc, controller=c) if c else quadctl.run(sc)
            times[name].append(time.perf_counter() - t)
    m = statistics.median
    print(f"4 s circle, {n} controller updates, {repeats} interleaved repeats, medians")
    for name, ts in times.items():
        print(f"  {name:24s} {1e3 * m(ts):7.2f} ms   {1e6 * m(ts) / n:6.2f} µs per update")


CAMPAIGN = """
[campaign]
name = "ray-speed"
base = "circle"
runs = {draws}
seed = 1
controllers = ["mpc-hinf"]
set = {{ "duration_s" = 1.0 }}

[[vary]]
key = "plant.mass_scale"
dist = "uniform"
low = 0.7
high = 1.3
"""


def speed_ray(draws):
    import ray

    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "ray-speed.toml")
        with open(path, "w") as f:
            f.write(CAMPAIGN.format(draws=draws))
        camp = quadctl.Campaign.load(path)
        t = time.perf_counter()
        local = camp.run(jobs=2)
        local_s = time.perf_counter() - t
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
        try:
            t = time.perf_counter()
            remote = camp.run_ray(chunk=250)
            ray_s = time.perf_counter() - t
        finally:
            ray.shutdown()
    assert remote.runs_csv() == local.runs_csv(), "run_ray differs from run"
    n = len(local)
    print(f"{n} runs (1 s circle), identical rows")
    print(f"  Campaign.run(jobs=2):         {n / local_s:8.1f} runs/s ({local_s:.1f} s)")
    print(f"  Campaign.run_ray(chunk=250):  {n / ray_s:8.1f} runs/s ({ray_s:.1f} s, Ray start-up excluded)")
    print(f"  ratio: {local_s / ray_s:.3f}")


if __name__ == "__main__":
    what = sys.argv[1] if len(sys.argv) > 1 else "run"
    if what == "run":
        speed_run(int(sys.argv[2]) if len(sys.argv) > 2 else 21)
    elif what == "controller":
        speed_controller(int(sys.argv[2]) if len(sys.argv) > 2 else 11)
    elif what == "ray":
        speed_ray(int(sys.argv[2]) if len(sys.argv) > 2 else 10000)
    else:
        sys.exit(__doc__)
