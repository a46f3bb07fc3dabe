#!/usr/bin/env python3
"""Reference values of the geometric SE(3) law (docs/se3.md, S33), written from RotorPy's
`SE3Control.update` (rotorpy/controllers/quadrotor_control.py) line by line, in plain Python so
it needs nothing but the standard library:

    python3 tools/se3_reference.py            # write crates/quadctl/tests/data/se3.json
    python3 tools/se3_reference.py --check    # compare with the committed file instead

RotorPy's conventions are kept as it writes them: quaternions [x, y, z, w] (scipy's order),
normalised before use as scipy's Rotation.from_quat does; e_R = vee(S) with
S = 0.5 (R_des^T R - R^T R_des) read as [-S12, S02, -S01]; w_des = [0, 0, yaw_dot]; the moment
J(-kp_att e_R - kd_att e_w) + w x (J w); the thrust F_des . (R e3). The vehicle is RotorPy's
Hummingbird (m = 0.5 kg, J = diag(3.65e-3, 3.68e-3, 7.03e-3) kg m^2, g = 9.81) with its gains.
Nothing here uses quadctl. The states include large attitude errors (80 deg of roll, a vehicle
nearly upside down, a heading 170 deg off).
"""

import argparse
import json
import math
import sys
from pathlib import Path

OUT = Path(__file__).resolve().parent.parent / "crates" / "quadctl" / "tests" / "data" / "se3.json"

MASS = 0.5
INERTIA = [3.65e-3, 3.68e-3, 7.03e-3]
G = 9.81
KP_POS = [6.5, 6.5, 15.0]
KD_POS = [4.0, 4.0, 9.0]
KP_ATT = 544.0
KD_ATT = 46.64


def quat_to_matrix(q):
    """scipy's Rotation.from_quat(q).as_matrix() for q = [x, y, z, w] (normalised first)."""
    n = math.sqrt(sum(c * c for c in q))
    x, y, z, w = (c / n for c in q)
    return [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


def transpose(a):
    return [[a[j][i] for j in range(3)] for i in range(3)]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def normalize(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def se3_update(state, flat):
    """SE3Control.update(t, state, flat): returns (cmd_thrust, cmd_moment)."""
    pos_err = [state["x"][i] - flat["x"][i] for i in range(3)]
    dpos_err = [state["v"][i] - flat["x_dot"][i] for i in range(3)]
    F_des = [
        MASS * (-KP_POS[i] * pos_err[i] - KD_POS[i] * dpos_err[i] + flat["x_ddot"][i] + (G if i == 2 else 0.0))
        for i in range(3)
    ]
    R = quat_to_matrix(state["q"])
    b3 = [R[0][2], R[1][2], R[2][2]]
    u1 = sum(F_des[i] * b3[i] for i in range(3))
    b3_des = normalize(F_des)
    yaw_des = flat["yaw"]
    c1_des = [math.cos(yaw_des), math.sin(yaw_des), 0.0]
    b2_des = normalize(cross(b3_des, c1_des))
    b1_des = cross(b2_des, b3_des)
    R_des = [[b1_des[i], b2_des[i], b3_des[i]] for i in range(3)]
    S_err = [
        [0.5 * (a - b) for a, b in zip(row_a, row_b)]
        for row_a, row_b in zip(matmul(transpose(R_des), R), matmul(transpose(R), R_des))
    ]
    att_err = [-S_err[1][2], S_err[0][2], -S_err[0][1]]
    w = state["w"]
    w_des = [0.0, 0.0, flat["yaw_dot"]]
    w_err = [w[i] - w_des[i] for i in range(3)]
    jw = [INERTIA[i] * w[i] for i in range(3)]
    gyro = cross(w, jw)
    u2 = [INERTIA[i] * (-KP_ATT * att_err[i] - KD_ATT * w_err[i]) + gyro[i] for i in range(3)]
    return u1, u2, R_des


def quat_from_euler(roll, pitch, yaw):
    """[x, y, z, w] of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return [
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    ]


CASES = [
    # name, x, v, euler (roll, pitch, yaw), w, flat x, x_dot, x_ddot, yaw, yaw_dot
    ("hover", [0, 0, 1], [0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 1], [0, 0, 0], [0, 0, 0], 0.0, 0.0),
    ("tracking", [1.02, -0.03, 0.49], [0.1, 1.2, 1.3], [0.05, -0.04, 0.1], [0.3, -0.2, 0.05],
     [1.0, 0.0, 0.5], [0.0, 1.257, 1.257], [-1.579, 0.0, 0.0], 0.2, 0.4),
    ("roll 80 deg", [0, 0, 2], [0.5, 0, -0.3], [math.radians(80), 0.1, 0.3], [2.0, -1.0, 0.5],
     [0.2, 0.1, 2.0], [0, 0, 0], [0, 0, 0], 0.0, 0.0),
    ("nearly upside down", [0, 0, 2], [0, 0, -1], [math.radians(150), math.radians(-20), 0.5],
     [-3.0, 4.0, 1.0], [0, 0, 2.5], [0, 0, 0.5], [0, 0, 1.0], 1.0, -0.5),
    ("heading 170 deg off", [3, -2, 1], [1, 2, 0], [0.2, -0.3, math.radians(170)], [0.1, 0.1, -2.0],
     [3.5, -2.5, 1.2], [1.5, 1.5, 0.1], [0.3, -0.2, 0.1], 0.0, 0.3),
    ("unnormalised quaternion", [0, 0, 0], [0, 0, 0], None, [0, 0, 0],
     [0.1, 0.1, 0.1], [0, 0, 0], [0, 0, 0], -2.0, 0.0),
]


def cases():
    out = []
    for name, x, v, euler, w, fx, fv, fa, yaw, yaw_dot in CASES:
        q = quat_from_euler(*euler) if euler else [0.1, -0.2, 0.3, 1.9]
        state = {"x": x, "v": v, "q": q, "w": w}
        flat = {"x": fx, "x_dot": fv, "x_ddot": fa, "yaw": yaw, "yaw_dot": yaw_dot}
        u1, u2, r_des = se3_update(state, flat)
        out.append({
            "name": name,
            "state": state,
            "flat": flat,
            "thrust_n": u1,
            "moment_n_m": u2,
            "r_des": r_des,
        })
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args()
    data = {"vehicle": {"mass_kg": MASS, "inertia_kg_m2": INERTIA, "gravity_m_s2": G}, "cases": cases()}
    text = json.dumps(data, indent=1) + "\n"
    if args.check:
        if OUT.read_text() != text:
            sys.exit(f"{OUT} differs from what this script writes")
        print("se3.json is current")
    else:
        OUT.write_text(text)
        print(f"wrote {OUT}")


if __name__ == "__main__":
    main()
