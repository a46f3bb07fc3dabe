#!/usr/bin/env python3
"""Reference values of the rotor wrench (S25), computed independently of quadctl with numpy.

Writes crates/quadctl/tests/data/rotor_wrench.json: for a few vehicles and states (attitude,
velocity, body rate, rotor speeds, wind) the body force F_b [N] and moment M_b [N·m] of (S25):

    v_a = R^T (v - w),  v_i = v_a + omega x r_i
    T_i = k_eta Omega_i^2 + k_h (v_i,x^2 + v_i,y^2)
    H_i = -Omega_i diag(k_d, k_d, k_z) v_i
    D   = -|v_a| diag(c_D) v_a
    F_b = sum_i (T_i e3 + H_i) + D
    M_b = sum_i r_i x (T_i e3 + H_i) + sum_i s_i k_m Omega_i^2 e3
          - k_flap sum_i Omega_i (v_i x e3) - J_r omega x e3 sum_i s_i Omega_i

With aero off only T_i = k_eta Omega_i^2, the reaction torques and the gyroscopic term remain.
R is the rotation matrix of the unit quaternion q = (w, x, y, z), body -> inertial (Hamilton).

Run: python3 tools/rotor_wrench_reference.py
"""
import json
import os

import numpy as np


def rotation(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def wrench(p, aero, q, v, omega, speeds, wind):
    e3 = np.array([0.0, 0.0, 1.0])
    r_all = np.array(p["positions"])
    s_all = np.array(p["spins"])
    v_a = rotation(q).T @ (v - wind) if aero else np.zeros(3)
    force = np.zeros(3)
    moment = np.zeros(3)
    for r, s, om in zip(r_all, s_all, speeds):
        v_i = v_a + np.cross(omega, r)
        thrust = p["k_eta"] * om**2
        h_force = np.zeros(3)
        if aero:
            thrust += p["k_h"] * (v_i[0] ** 2 + v_i[1] ** 2)
            h_force = -om * np.diag([p["k_d"], p["k_d"], p["k_z"]]) @ v_i
            moment += -p["k_flap"] * om * np.cross(v_i, e3)
        f_i = thrust * e3 + h_force
        force += f_i
        moment += np.cross(r, f_i) + s * p["k_m"] * om**2 * e3
    moment += -p["rotor_inertia"] * np.cross(omega, e3) * np.dot(s_all, speeds)
    if aero:
        force += -np.linalg.norm(v_a) * np.diag(p["drag"]) @ v_a
    return force, moment


def main():
    d = 0.17 / np.sqrt(2.0)
    hummingbird = {
        "positions": [[d, d, 0.0], [d, -d, 0.0], [-d, -d, 0.0], [-d, d, 0.0]],
        "spins": [1.0, -1.0, 1.0, -1.0],
        "k_eta": 5.57e-6, "k_m": 1.36e-7, "k_d": 1.19e-4, "k_z": 2.32e-4, "k_h": 3.39e-3,
        "k_flap": 0.0, "rotor_inertia": 0.0, "drag": [5e-3, 5e-3, 1e-2],
    }
    # Every term switched on, with rotors off the body plane (r_i,z != 0) so that the
    # r_i x H_i moments have all three components.
    full = dict(hummingbird)
    full.update({
        "positions": [[0.2, 0.03, 0.02], [0.01, 0.19, -0.01], [-0.18, -0.02, 0.015],
                      [0.02, -0.21, 0.0]],
        "k_flap": 2.0e-5, "rotor_inertia": 3.0e-5, "drag": [6e-3, 4e-3, 1.2e-2],
    })
    states = [
        # name, q (w, x, y, z), v [m/s], omega [rad/s], speeds [rad/s], wind [m/s]
        ("hover_in_wind", [1, 0, 0, 0], [0, 0, 0], [0, 0, 0], [470, 470, 470, 470], [3, -1, 0.5]),
        ("tilted_flight", [0.95, 0.1, -0.2, 0.3], [4.0, -2.0, 1.0], [0.5, -0.8, 1.2],
         [500, 430, 520, 410], [1.0, 2.0, -0.3]),
        ("fast_spin", [0.7, -0.3, 0.5, 0.4], [-6.0, 3.0, -2.0], [-2.0, 3.0, -1.5],
         [900, 1100, 800, 1000], [-2.0, 0.0, 1.0]),
    ]
    cases = []
    for vname, params in (("hummingbird", hummingbird), ("all_terms", full)):
        for aero in (True, False):
            for name, q, v, om, speeds, wind in states:
                q = np.array(q, float)
                q = q / np.linalg.norm(q)
                f, m = wrench(params, aero, q, np.array(v, float), np.array(om, float),
                              np.array(speeds, float), np.array(wind, float))
                cases.append({
                    "name": f"{vname}/{name}/aero_{'on' if aero else 'off'}",
                    "params": params, "aero": aero, "q_wxyz": q.tolist(), "velocity": v,
                    "body_rate": om, "rotor_speeds": speeds, "wind": wind,
                    "force_b": f.tolist(), "torque_b": m.tolist(),
                })
    here = os.path.dirname(os.path.abspath(__file__))
    out = os.path.join(here, "..", "crates", "quadctl", "tests", "data", "rotor_wrench.json")
    with open(out, "w") as fh:
        json.dump({"generator": "tools/rotor_wrench_reference.py", "cases": cases}, fh, indent=1)
        fh.write("\n")
    print(f"wrote {len(cases)} cases to {os.path.normpath(out)}")


if __name__ == "__main__":
    main()
