"""A controller written in Python, flown on quadctl's plant (docs/extending.md §2).

Any object with ``update(t, measurement, reference)`` is a controller: it returns the
collective thrust [N] and body torque [N·m] (or rotor speeds). The plant, the wind, the
sensing and the metrics stay in Rust; the GIL is taken only around each call.

    python examples/python_controller.py
"""

import math

import numpy as np

import quadctl


class PdHover:
    """PD position loop -> thrust direction and attitude; PD attitude loop -> body torque."""

    period_s = 0.002  # runs every other plant step (a multiple of timing.plant_step_s)

    def __init__(self, mass=0.74, gravity=9.81, inertia=(0.004, 0.004, 0.0084),
                 kp=4.0, kd=3.0, ka=100.0, kw=20.0):
        self.mass, self.gravity = mass, gravity
        self.inertia = np.asarray(inertia)
        self.kp, self.kd, self.ka, self.kw = kp, kd, ka, kw
        self.updates = 0

    def reset(self, measurement):
        self.updates = 0

    def update(self, t, m, r):
        self.updates += 1
        force = self.mass * (r.acceleration + self.kp * (r.position - m.position)
                             + self.kd * (r.velocity - m.velocity)
                             + np.array([0.0, 0.0, self.gravity]))
        s, c = math.sin(r.yaw), math.cos(r.yaw)
        norm = max(np.linalg.norm(force), 1e-9)
        roll = math.asin(max(-0.5, min(0.5, (s * force[0] - c * force[1]) / norm)))
        pitch = max(-0.5, min(0.5, math.atan2(c * force[0] + s * force[1], force[2])))
        eta_d = np.array([roll, pitch, r.yaw])
        w, x, y, z = m.attitude
        body_z = np.array([2 * (x * z + w * y), 2 * (y * z - w * x), w * w - x * x - y * y + z * z])
        thrust = float(force @ body_z)
        e = m.eta - eta_d
        e[2] = (e[2] + math.pi) % (2 * math.pi) - math.pi
        torque = self.inertia * (-self.ka * e - self.kw * m.body_rate)
        return {"thrust": thrust, "torque": torque, "attitude_ref": eta_d}


class Broken(PdHover):
    """Raises after a tenth of a second: the run ends ``controller_error`` with the message."""

    def update(self, t, m, r):
        if t >= 0.1:
            raise ValueError("sensor fusion lost the vehicle")
        return super().update(t, m, r)


def main():
    # The paper's circle, started on the path (the built-in starts 0.5 m off it, yawed).
    sc = quadctl.Scenario.load("circle").with_values({
        "duration_s": 10.0,
        "initial.position_m": [0.5, 0.0, 1.0],
        "initial.euler_rad": [0.0, 0.0, 0.0],
    })
    controller = PdHover()
    run = quadctl.run(sc, controller=controller)
    print("PD in Python:", run.termination, "after", controller.updates, "updates")
    t = run.trace["t_s"]
    ex = run.trace["x_m"] - run.trace["x_ref_m"]
    ey = run.trace["y_m"] - run.trace["y_ref_m"]
    before = t < 5.0
    print("  largest |error| before the first gust [m]:", round(float(np.abs(np.r_[ex[before], ey[before]]).max()), 5))
    assert run.metrics["controller"] == "python"
    assert controller.updates == 5000  # 10 s at 2 ms
    # Before the first gust (force_x = 1 N from 5 s) the PD tracks the circle closely ...
    assert np.abs(np.r_[ex[before], ey[before]]).max() < 0.05
    # ... after it, without integral action, x settles off by F / (m k_p) (the test can fail:
    # a wrong thrust direction or sign would not give this number).
    offset = 1.0 / (controller.mass * controller.kp)
    print(f"  x offset at 10 s: {ex[-1]:.4f} m (F/(m kp) = {offset:.4f} m)")
    assert abs(ex[-1] - offset) < 0.05 * offset

    broken = quadctl.run(sc, controller=Broken())
    print("A controller that raises:", broken.termination)
    assert broken.metrics["termination"]["kind"] == "controller_error"
    assert "ValueError: sensor fusion lost the vehicle" in broken.metrics["termination"]["detail"]


if __name__ == "__main__":
    main()
