#!/usr/bin/env python3
"""Regenerate the reference vectors of crates/quadctl/tests/data/ from docs/ alone.

    python3 tools/reference_vectors.py            # write rotational.json and control.json
    python3 tools/reference_vectors.py --check    # compare with the committed files instead

Needs numpy, scipy and sympy (`pip install numpy scipy sympy`). Nothing here uses quadctl: the
rotational terms come from symbolic algebra (sympy: M = W^T J W, the Christoffel symbols of M,
dM/dt by differentiation, the paper's printed c_ij typed in as printed), the control laws from
numpy/scipy transcriptions of docs/control.md: the H-infinity law (S21), the filter (S20) by an
exact zero-order-hold discretisation (matrix exponential), the E-SSPC (S13)-(S18) with scipy's
DARE solver and a condensed least-squares solve, the inversion (S19) and the backstepping
attitude law (S23).

The test points (angles, rates, errors, integrals) are fixed data below, so a rerun writes the
same files; `--check` reports the largest difference from the committed ones.
"""

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np
import scipy.linalg
import sympy as sp

DATA = Path(__file__).resolve().parent.parent / "crates" / "quadctl" / "tests" / "data"

# Nominal vehicle and default tunings (docs/model.md (S8), docs/control.md).
MASS = 0.74
GRAVITY = 9.81
INERTIA = [0.004, 0.004, 0.0084]
HINF = {"w1": 0.1, "w2": 3.0, "w3": 9.0, "wu": 1.5}
H_ATT = 0.001
FILTER_OMEGA = 30.0
DT = 0.05
HEIGHT = {"horizon": 3, "control_horizon": 3, "q": [1.0, 0.8, 10.0], "r": [0.05]}
XY = {"horizon": 10, "control_horizon": 10, "q": [26.0, 35.0, 20.0, 26.0, 35.0, 20.0], "r": [75.0, 75.0]}
BACKSTEPPING_GAINS = {
    "phi": [32.8507, 111.1238, 89.9898],
    "theta": [32.8507, 111.1238, 89.9898],
    "psi": [32.8175, 52.9559, 89.922],
}
STEP_ETA_C = [0.1, -0.2, 0.3]
STEP_SAMPLES = 6

ROTATIONAL_POINTS = [{'case': 'diag_nominal',
  'J': [[0.004, 0.0, 0.0], [0.0, 0.004, 0.0], [0.0, 0.0, 0.0084]],
  'eta': [-0.436, -0.293, 1.784],
  'eta_dot': [-0.259, -0.075, -0.741],
  'eta_ddot': [-1.368, 0.649, 0.361]},
 {'case': 'diag_nominal',
  'J': [[0.004, 0.0, 0.0], [0.0, 0.004, 0.0], [0.0, 0.0, 0.0084]],
  'eta': [0.707, -0.403, 2.693],
  'eta_dot': [-0.759, 0.902, -0.467],
  'eta_ddot': [-0.061, 0.789, -1.257]},
 {'case': 'diag_nominal',
  'J': [[0.004, 0.0, 0.0], [0.0, 0.004, 0.0], [0.0, 0.0, 0.0084]],
  'eta': [0.374, -0.448, -2.51],
  'eta_dot': [-0.3, 0.903, -1.622],
  'eta_ddot': [-0.158, 0.449, -1.344]},
 {'case': 'full_example',
  'J': [[0.004, -0.0004, 0.0003], [-0.0004, 0.004, -0.0002], [0.0003, -0.0002, 0.0084]],
  'eta': [-0.593, -0.653, 0.591],
  'eta_dot': [0.777, 0.829, -0.959],
  'eta_ddot': [-1.209, -1.412, 0.542]},
 {'case': 'full_example',
  'J': [[0.004, -0.0004, 0.0003], [-0.0004, 0.004, -0.0002], [0.0003, -0.0002, 0.0084]],
  'eta': [0.074, 0.7, -0.03],
  'eta_dot': [0.258, 0.313, -0.131],
  'eta_ddot': [1.27, -0.093, -0.066]},
 {'case': 'full_example',
  'J': [[0.004, -0.0004, 0.0003], [-0.0004, 0.004, -0.0002], [0.0003, -0.0002, 0.0084]],
  'eta': [-0.256, -0.386, -0.867],
  'eta_dot': [0.061, 0.071, 0.434],
  'eta_ddot': [0.277, 0.53, 0.537]}]

HINF_POINTS = [{'eta': [-0.15137776095681, -0.2047326195265614, 0.02402746695783531],
  'eta_dot': [0.71616691956813, 0.20533536477859204, -1.1066152844642057],
  'eta_r': [-0.11139024104661199, -0.237305497231377, -0.08664998579988281],
  'eta_r_dot': [-0.5334716608901298, 0.0005681960497883054, -0.006717644716785598],
  'eta_r_ddot': [0.07736994843126865, 3.764742552236191, 1.5399705732293798],
  'sigma': [0.046227180136693954, -0.0025242698959952875, -0.005680329146926233]},
 {'eta': [-0.26597462878057376, 0.4006658441299912, 2.948415936559349],
  'eta_dot': [-0.17079000897024255, -1.53738031423064, 1.0579839096946695],
  'eta_r': [-0.1806816673812735, 0.3922871427583046, 3.070538552343085],
  'eta_r_dot': [-0.8887779066221493, -0.15969733379173645, -0.9562532827978598],
  'eta_r_ddot': [1.1125511762741453, 1.9213114045611217, -3.6798316390411334],
  'sigma': [0.002205132114023921, 0.0437476246824796, 0.015098692647927014]},
 {'eta': [0.20383144872599057, -0.1276379975868116, 1.2531211058665725],
  'eta_dot': [1.142374046351362, -1.8936576048037845, 1.376427434518971],
  'eta_r': [0.3392025044430022, -0.2984421347374242, 1.134220389605251],
  'eta_r_dot': [-0.4258410785075568, -0.698155516380238, -0.5704885319599498],
  'eta_r_ddot': [-1.8294877834529921, 0.6468604257894537, 2.2496807395744733],
  'sigma': [-0.00654163025875696, 0.03829735907244834, 0.04569055645120128]},
 {'eta': [-0.008715825659151633, 0.38174326776681766, 0.3058447284974779],
  'eta_dot': [1.8647973939694138, -1.1787872531139358, -1.773844844615743],
  'eta_r': [-0.07912756541340718, 0.27610425777845, 0.282204447692295],
  'eta_r_dot': [0.15958077385443126, 0.5767889802688366, -0.9265823222589187],
  'eta_r_ddot': [1.7225161773158746, 2.253847453333451, 2.2478484548686932],
  'sigma': [-0.039613005081911914, 0.0035525001767130124, -0.00576640739329802]},
 {'eta': [-0.22187331573103253, 0.1645285905513375, -0.8573985159375388],
  'eta_dot': [-1.6045030339272301, 1.2480611877079246, 1.7875518783410116],
  'eta_r': [-0.1659342280558962, 0.08810771947646547, -0.7425346171453722],
  'eta_r_dot': [0.859193590649322, 0.08177173837638052, -0.9740901679522449],
  'eta_r_ddot': [1.2947741558072732, 2.140613319631032, 0.0211057954123417],
  'sigma': [0.002003735943405291, -0.009421751638266716, 0.009629317200476828]},
 {'eta': [-0.44075426102052917, -0.39628944618579764, -1.3707241304331566],
  'eta_dot': [-1.706281402728178, 0.40003152592251334, 1.204254123174357],
  'eta_r': [-0.40635154877726676, -0.4804748791834028, -1.4456341423864278],
  'eta_r_dot': [0.7641662304369441, -0.7287669983755392, -0.46566770558947246],
  'eta_r_ddot': [-3.4797846582461234, 4.630921066503053, -2.9442745373733183],
  'sigma': [0.038102248709249734, 0.0058457665935556236, 0.046391911345897194]}]

HEIGHT_MOVE_POINTS = [{'x': [-0.2855097304945815, -0.20629351489619163, 0.10004004333213645], 'cos_theta_cos_phi': 0.9},
 {'x': [-0.21336090764226223, 0.3750715150291668, -0.3849184260243046], 'cos_theta_cos_phi': 0.9},
 {'x': [-0.19782466581538072, -0.3942214388007972, -0.1673454339409276], 'cos_theta_cos_phi': 0.9}]

XY_MOVE_POINTS = [{'x': [-0.3644953202579596,
        -0.36538905602640037,
        -0.259142977775218,
        0.29200180834757083,
        0.42057972835609303,
        -0.429976153976354],
  'thrust_n': 9.0},
 {'x': [-0.201650151750287,
        0.398566363595118,
        0.16612427395917506,
        0.0036244524737076844,
        -0.07297292690937296,
        0.27488696097724996],
  'thrust_n': 9.0},
 {'x': [-0.4371268506805698,
        0.4259669437662632,
        -0.1399698589966577,
        0.3628460800466029,
        0.4000283207172617,
        -0.4069933101822304],
  'thrust_n': 9.0}]

INVERSION_POINTS = [{'u_bar': [0.3753861049757701, 0.11691570589170375], 'psi': -2.7572566640303773, 'tilt_max': 0.5},
 {'u_bar': [0.5917963945054029, -0.5865309502353928], 'psi': -1.8022267690988016, 'tilt_max': 0.5},
 {'u_bar': [-0.4058051923758411, -0.4111532953422201], 'psi': 1.9711695675085537, 'tilt_max': 0.5},
 {'u_bar': [0.21234945630132462, -0.13447306539291942], 'psi': -1.189760555256045, 'tilt_max': 0.5},
 {'u_bar': [-0.3082813963726279, 0.5959977844623771], 'psi': -2.110663365199652, 'tilt_max': 0.5}]

BACKSTEPPING_POINTS = [{'eta': [-0.2373491573847124, -0.23974017249805968, 0.46542866959240614],
  'eta_dot': [1.1560044337134006, 1.9458666129115199, 1.6630816956178096],
  'eta_d': [-0.1822539682477864, -0.23200958356568457, 0.3737494828816799],
  'eta_d_dot': [-0.9742136591045869, 0.546880026731583, 0.012262262437296778],
  'eta_d_ddot': [-0.24875703747914102, 0.40441960487468975, 0.4538918802893246],
  'chi': [0.011705316282165493, -0.014775158132376488, -0.0495310705639198]},
 {'eta': [0.19297094781393165, 0.49139863525373917, 0.037218238621450794],
  'eta_dot': [-0.6987851491441619, 0.021160474288337117, 0.9091938044549344],
  'eta_d': [0.3651742823043022, 0.5961042340872054, -0.10499935883023631],
  'eta_d_dot': [-0.6807979350069835, -0.21106256418952252, 0.01546181565216953],
  'eta_d_ddot': [4.839183762240252, -1.1616425535311858, 1.7991335528052934],
  'chi': [-0.0439804371572412, 0.004344656872712918, -0.025323864559200094]},
 {'eta': [0.11101952085837496, -0.11243644403059139, 2.068148163017854],
  'eta_dot': [0.8888885804923143, -1.2806053346611135, -1.6398463004287063],
  'eta_d': [-0.0746218111288387, -0.28705364465427463, 2.1478092403388307],
  'eta_d_dot': [0.6250910649286552, -0.97688573206221, -0.3711549472598976],
  'eta_d_ddot': [-2.7313068217328618, -4.784586065236281, 3.8867808501693073],
  'chi': [0.03728545841716756, 0.010416463895951321, -0.024691833656067676]},
 {'eta': [0.013470678407563108, -0.08965719168648156, -1.1386539623390617],
  'eta_dot': [-1.9187659656949752, 0.37632077545428766, 0.2198422922829666],
  'eta_d': [-0.09739627901783643, -0.23905658778702893, -1.1306306427137214],
  'eta_d_dot': [-0.22440117728443432, 0.9715821604026191, -0.3742714009607775],
  'eta_d_ddot': [-1.1734945810196038, -2.7002477777624434, 4.082086052790842],
  'chi': [0.007225210483369812, 0.02182700220050758, -0.049152800289996613]}]


# ---------------------------------------------------------------------------------------------
# Rotational terms, symbolically (docs/model.md (S1), (S2), (S4), (S5)).

PHI, THETA, PSI = sp.symbols("phi theta psi", real=True)
ETA = [PHI, THETA, PSI]
RATES = sp.symbols("phi_d theta_d psi_d", real=True)


def rotation():
    c, s = sp.cos, sp.sin
    rx = sp.Matrix([[1, 0, 0], [0, c(PHI), -s(PHI)], [0, s(PHI), c(PHI)]])
    ry = sp.Matrix([[c(THETA), 0, s(THETA)], [0, 1, 0], [-s(THETA), 0, c(THETA)]])
    rz = sp.Matrix([[c(PSI), -s(PSI), 0], [s(PSI), c(PSI), 0], [0, 0, 1]])
    return rz * ry * rx


def w_matrix():
    c, s = sp.cos, sp.sin
    return sp.Matrix(
        [
            [1, 0, -s(THETA)],
            [0, c(PHI), s(PHI) * c(THETA)],
            [0, -s(PHI), c(PHI) * c(THETA)],
        ]
    )


def christoffel(m):
    """C_ij = sum_k 1/2 (dM_ij/deta_k + dM_ik/deta_j - dM_jk/deta_i) etadot_k."""
    c = sp.zeros(3, 3)
    for i in range(3):
        for j in range(3):
            c[i, j] = sum(
                sp.Rational(1, 2)
                * (sp.diff(m[i, j], ETA[k]) + sp.diff(m[i, k], ETA[j]) - sp.diff(m[j, k], ETA[i]))
                * RATES[k]
                for k in range(3)
            )
    return c


def printed_paper_c(ixx, iyy, izz):
    """The paper's printed c_ij (its eq. after (11)), with the lost parentheses restored."""
    c, s = sp.cos, sp.sin
    pd, td, yd = RATES
    cf, sf, ct, st = c(PHI), s(PHI), c(THETA), s(THETA)
    return sp.Matrix(
        [
            [
                0,
                (iyy - izz) * (td * cf * sf + yd * sf**2 * ct) + (izz - iyy) * yd * cf**2 * ct - ixx * yd * ct,
                (izz - iyy) * yd * cf * sf * ct**2,
            ],
            [
                (izz - iyy) * (td * cf * sf + yd * sf**2 * ct) + (iyy - izz) * yd * cf**2 * ct + ixx * yd * ct,
                (izz - iyy) * pd * cf * sf,
                -ixx * yd * st * ct + iyy * yd * sf**2 * ct * st + izz * yd * cf**2 * st * ct,
            ],
            [
                (iyy - izz) * yd * ct**2 * sf * cf - ixx * td * ct,
                (izz - iyy) * (td * cf * sf * st + pd * sf**2 * ct)
                + (iyy - izz) * pd * cf**2 * ct
                + ixx * yd * st * ct
                - iyy * yd * sf**2 * st * ct
                - izz * yd * cf**2 * st * ct,
                (iyy - izz) * pd * cf * sf * ct**2
                - iyy * td * sf**2 * ct * st
                - izz * td * cf**2 * ct * st
                + ixx * td * ct * st,
            ],
        ]
    )


def evaluate(expr, subs):
    """A sympy matrix evaluated at `subs` with 40 digits, as nested lists of floats."""
    value = expr.evalf(40, subs=subs)
    return [[float(value[i, j]) for j in range(value.shape[1])] for i in range(value.shape[0])]


def rotational_case(point):
    j = sp.Matrix([[sp.Float(x, 40) for x in row] for row in point["J"]])
    r, w = rotation(), w_matrix()
    m = w.T * j * w
    c = christoffel(m)
    mdot = sum((sp.diff(m, ETA[k]) * RATES[k] for k in range(3)), sp.zeros(3, 3))
    diagonal = all(point["J"][a][b] == 0.0 for a in range(3) for b in range(3) if a != b)
    subs = {**dict(zip(ETA, point["eta"])), **dict(zip(RATES, point["eta_dot"]))}
    subs = {k: sp.Float(v, 40) for k, v in subs.items()}
    eta_dot = sp.Matrix([sp.Float(x, 40) for x in point["eta_dot"]])
    eta_ddot = sp.Matrix([sp.Float(x, 40) for x in point["eta_ddot"]])
    tau = m * eta_ddot + c * eta_dot
    omega = w * eta_dot
    printed = None
    if diagonal:
        printed = evaluate(printed_paper_c(j[0, 0], j[1, 1], j[2, 2]), subs)
    return {
        "case": point["case"],
        "J": point["J"],
        "eta": point["eta"],
        "eta_dot": point["eta_dot"],
        "eta_ddot": point["eta_ddot"],
        "R": evaluate(r, subs),
        "W": evaluate(w, subs),
        "M": evaluate(m, subs),
        "C_christoffel": evaluate(c, subs),
        "C_printed_paper": printed,
        "Mdot": evaluate(mdot, subs),
        "tau_eta": [row[0] for row in evaluate(tau, subs)],
        "omega": [row[0] for row in evaluate(omega, subs)],
    }


# ---------------------------------------------------------------------------------------------
# Control laws, numerically (docs/control.md).


def design_m_c(eta, eta_dot):
    """M(eta) and the Christoffel C(eta, etadot) of the nominal diagonal J, as numpy arrays."""
    j = sp.diag(*[sp.Float(x, 40) for x in INERTIA])
    m = w_matrix().T * j * w_matrix()
    c = christoffel(m)
    subs = {**dict(zip(ETA, eta)), **dict(zip(RATES, eta_dot))}
    return np.array(evaluate(m, subs)), np.array(evaluate(c, subs))


def wrap(angle):
    """To (-pi, pi]."""
    a = math.remainder(angle, 2.0 * math.pi)
    return math.pi if a == -math.pi else a


def hinf_case(point):
    """(S21): tau = M etar'' + C eta' - M (a e' + b e) - (C + wu^-2 I) s."""
    w1, w2, w3, wu = HINF["w1"], HINF["w2"], HINF["w3"], HINF["wu"]
    a = math.sqrt(w2 * w2 + 2.0 * w1 * w3) / w1
    b = w3 / w1
    eta, eta_dot = np.array(point["eta"]), np.array(point["eta_dot"])
    e = eta - np.array(point["eta_r"])
    e[2] = wrap(e[2])
    e_dot = eta_dot - np.array(point["eta_r_dot"])
    sigma = np.array(point["sigma"])
    s = e_dot + a * e + b * sigma
    m, c = design_m_c(point["eta"], point["eta_dot"])
    tau = m @ np.array(point["eta_r_ddot"]) + c @ eta_dot - m @ (a * e_dot + b * e) - (c + np.eye(3) / wu**2) @ s
    return {**point, "tau_eta": tau.tolist(), "sigma_after": (sigma + H_ATT * e).tolist()}


def filter_block():
    """(S20), one axis: the exact zero-order-hold transition over h_att (Van Loan's block
    exponential of [[A, B], [0, 0]])."""
    w = FILTER_OMEGA
    a = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [-(w**3), -3.0 * w * w, -3.0 * w]])
    b = np.array([0.0, 0.0, w**3])
    block = np.zeros((4, 4))
    block[:3, :3] = a
    block[:3, 3] = b
    e = scipy.linalg.expm(block * H_ATT)
    phi, gamma = e[:3, :3], e[:3, 3]
    states = np.zeros((3, 3))  # row: [eta_f, eta_f', eta_f''], column: axis
    samples = []
    for k in range(STEP_SAMPLES):
        # Use, then advance.
        samples.append(
            {
                "k": k,
                "eta_r": states[0].tolist(),
                "eta_r_dot": states[1].tolist(),
                "eta_r_ddot": states[2].tolist(),
            }
        )
        states = phi @ states + np.outer(gamma, STEP_ETA_C)
    return {
        "kind": "third-order",
        "omega_rad_s": FILTER_OMEGA,
        "h_att_s": H_ATT,
        "Phi": phi.tolist(),
        "Gamma": gamma.tolist(),
        "step_response": {
            "eta_c": STEP_ETA_C,
            "start": [0, 0, 0],
            "order": "use then advance",
            "samples": samples,
        },
    }


def prediction(a, b, n2, nu):
    """(S15): F and G, the input held at its last free move beyond Nu."""
    n, m = b.shape
    f = np.vstack([np.linalg.matrix_power(a, j) for j in range(1, n2 + 1)])
    g = np.zeros((n2 * n, nu * m))
    for j in range(1, n2 + 1):
        for i in range(nu):
            if i == nu - 1 and j > nu:
                blk = sum(np.linalg.matrix_power(a, j - 1 - l) @ b for l in range(nu - 1, j))
            elif i <= j - 1:
                blk = np.linalg.matrix_power(a, j - 1 - i) @ b
            else:
                continue
            g[(j - 1) * n : j * n, i * m : (i + 1) * m] = blk
    return f, g


def first_move_gain(a, b, q, r, p, n2, nu):
    """(S16)-(S17): the first move of U* = -(G'QG + R)^-1 G'Q F x, as a gain u = -K x."""
    f, g = prediction(a, b, n2, nu)
    n, m = b.shape
    qbar = scipy.linalg.block_diag(*([q] * (n2 - 1) + [q + p]))
    rbar = scipy.linalg.block_diag(*([r] * nu))
    h = g.T @ qbar @ g + rbar
    k_all = scipy.linalg.cho_solve(scipy.linalg.cho_factor(h), g.T @ qbar @ f)
    return k_all[:m, :]


def esspc_block():
    a1 = np.array([[1.0, DT, 0.0], [0.0, 1.0, 0.0], [DT, 0.0, 1.0]])
    # Height: B_z = beta [0, dt/m, 0] (S14); hover beta = 1 (S18).
    qz, rz = np.diag(HEIGHT["q"]), np.diag(HEIGHT["r"])
    bz = lambda beta: np.array([[0.0], [beta * DT / MASS], [0.0]])
    pz = scipy.linalg.solve_discrete_are(a1, bz(1.0), qz, rz)
    kz = first_move_gain(a1, bz(1.0), qz, rz, pz, HEIGHT["horizon"], HEIGHT["control_horizon"])
    height_moves = []
    for point in HEIGHT_MOVE_POINTS:
        k = first_move_gain(a1, bz(point["cos_theta_cos_phi"]), qz, rz, pz, HEIGHT["horizon"], HEIGHT["control_horizon"])
        height_moves.append({**point, "u": (-k @ np.array(point["x"])).tolist()})
    # x-y: B_xy = U1 dt/m on rows 2 and 5; hover U1 = m g.
    axy = scipy.linalg.block_diag(a1, a1)
    qxy, rxy = np.diag(XY["q"]), np.diag(XY["r"])

    def bxy(thrust):
        b = np.zeros((6, 2))
        b[1, 0] = b[4, 1] = thrust * DT / MASS
        return b

    pxy = scipy.linalg.solve_discrete_are(axy, bxy(MASS * GRAVITY), qxy, rxy)
    kxy = first_move_gain(axy, bxy(MASS * GRAVITY), qxy, rxy, pxy, XY["horizon"], XY["control_horizon"])
    xy_moves = []
    for point in XY_MOVE_POINTS:
        k = first_move_gain(axy, bxy(point["thrust_n"]), qxy, rxy, pxy, XY["horizon"], XY["control_horizon"])
        xy_moves.append({**point, "u": (-k @ np.array(point["x"])).tolist()})
    return {
        "position_step_s": DT,
        "height": {"P_dare": pz.tolist(), "K_hover": kz.tolist(), "moves": height_moves},
        "xy": {"P_dare": pxy.tolist(), "K_hover": kxy.tolist(), "moves": xy_moves},
        "note": "u = first optimal move (S17); B_z = beta * [0, dt/m, 0], beta = cos(theta)cos(phi); "
        "B_xy = U1 * dt/m on rows 2 and 5",
    }


def inversion_case(point):
    """(S19) steps 2-3: the tilt limit, then the attitude command with the measured yaw."""
    ux, uy = point["u_bar"]
    limit = math.sin(point["tilt_max"])
    norm = math.hypot(ux, uy)
    limited = norm > limit
    if limited:
        ux, uy = ux * limit / norm, uy * limit / norm
    c, s = math.cos(point["psi"]), math.sin(point["psi"])
    return {
        **point,
        "phi_c": math.asin(s * ux - c * uy),
        "theta_c": math.atan2(c * ux + s * uy, math.sqrt(1.0 - ux * ux - uy * uy)),
        "limited": limited,
    }


def backstepping_case(point):
    """(S23), attitude: v per axis, then Bouabdallah's torques."""
    v = []
    for axis, name in enumerate(("phi", "theta", "psi")):
        c1, c2, lam = BACKSTEPPING_GAINS[name]
        e1 = point["eta_d"][axis] - point["eta"][axis]
        if axis == 2:
            e1 = wrap(e1)
        chi = point["chi"][axis]
        e2 = point["eta_d_dot"][axis] + c1 * e1 + lam * chi - point["eta_dot"][axis]
        v.append(point["eta_d_ddot"][axis] + (1.0 - c1 * c1 + lam) * e1 + (c1 + c2) * e2 - c1 * lam * chi)
    ixx, iyy, izz = INERTIA
    pd, td, yd = point["eta_dot"]
    tau = [
        ixx * v[0] - (iyy - izz) * td * yd,
        iyy * v[1] - (izz - ixx) * pd * yd,
        izz * v[2] - (ixx - iyy) * pd * td,
    ]
    return {**point, "tau_eta": tau}


def control():
    return {
        "source": "independent Python implementation (tools/reference_vectors.py, numpy/scipy/sympy) "
        "of docs/control.md with its default tunings",
        "hinf": {
            **HINF,
            "h_att_s": H_ATT,
            "inertia_kg_m2": INERTIA,
            "cases": [hinf_case(p) for p in HINF_POINTS],
            "note": "sigma_after = sigma + h_att * e, e = eta - eta_r with the yaw error wrapped",
        },
        "filter": filter_block(),
        "esspc": esspc_block(),
        "inversion": [inversion_case(p) for p in INVERSION_POINTS],
        "backstepping_attitude": {
            "gains": BACKSTEPPING_GAINS,
            "cases": [backstepping_case(p) for p in BACKSTEPPING_POINTS],
            "note": "chi = integral of e1 = eta_d - eta (before this update); errors of yaw wrapped",
        },
    }


# ---------------------------------------------------------------------------------------------


def differences(new, old, path="", out=None):
    """Every numeric leaf of `new` against `old`: (path, |new - old|, |old|); structural
    mismatches raise."""
    out = [] if out is None else out
    if isinstance(new, dict):
        if set(new) != set(old):
            raise ValueError(f"{path}: keys {sorted(new)} vs {sorted(old)}")
        for k in new:
            differences(new[k], old[k], f"{path}.{k}", out)
    elif isinstance(new, list):
        if len(new) != len(old):
            raise ValueError(f"{path}: length {len(new)} vs {len(old)}")
        for i, (a, b) in enumerate(zip(new, old)):
            differences(a, b, f"{path}[{i}]", out)
    elif isinstance(new, bool) or isinstance(new, str) or new is None:
        if new != old and not isinstance(new, str):
            raise ValueError(f"{path}: {new!r} vs {old!r}")
    else:
        out.append((path, abs(new - old), abs(old)))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare with the committed files")
    parser.add_argument("--out", type=Path, default=DATA, help="folder to write (default: tests/data)")
    args = parser.parse_args()
    files = {
        "rotational.json": [rotational_case(p) for p in ROTATIONAL_POINTS],
        "control.json": control(),
    }
    if args.check:
        worst = 0.0
        for name, new in files.items():
            old = json.loads((DATA / name).read_text())
            diffs = differences(new, old)
            abs_max = max(d for _, d, _ in diffs)
            rel = max(d / max(o, 1e-300) if o > 0 else d for _, d, o in diffs)
            where = max(diffs, key=lambda t: t[1])[0]
            print(f"{name}: {len(diffs)} numbers, max |diff| {abs_max:.3e} (at {where}), max relative {rel:.3e}")
            worst = max(worst, abs_max)
        return 0 if worst <= 1e-9 else 1
    args.out.mkdir(parents=True, exist_ok=True)
    for name, data in files.items():
        (args.out / name).write_text(json.dumps(data, indent=1) + "\n")
        print(f"wrote {args.out / name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
