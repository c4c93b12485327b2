#!/usr/bin/env python3
"""SciPy's side of bench/compare: the tasks of bench_compare.c, the way a
SciPy user does them (scipy.signal, scipy.linalg, numpy).

    python3 bench/compare_scipy.py OUT_DIR [REPEATS [BUDGET_S]]

Run from the repository root. Writes OUT_DIR/times.csv and OUT_DIR/<task>.txt
in the layout of bench_compare.c. The Kiwi model is built from the parameter
file by its own reader and docs/model.md's formulas, as in tests/reference.
"""
import math
import os
import sys
import time

import numpy as np
import scipy
import scipy.linalg
import scipy.signal

TS = 1e-3                      # s
FREQUENCY = (0.5, 0.8, 1.3)    # Hz
DSTEPS, KEEP_EVERY = 1000000, 1000
ROBOTS, BATCH_STEPS = 1024, 1000


def read_params(path):
    p = {"n_2": 1.0}
    header = False
    with open(path, encoding="utf-8-sig") as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            if not header:
                header = True
                continue
            name, value, unit = (x.strip() for x in line.split(",")[:3])
            value = float(value)
            if unit == "deg":
                value *= math.pi / 180
            elif unit == "V/rpm":
                value *= 60 / (2 * math.pi)
            p[name] = value
    return p


def kiwi_model(path):
    p = read_params(path)
    theta = (p["beta"], math.pi, -p["beta"])
    J = np.array([[math.sin(t), -math.cos(t), -p["l"]] for t in theta]) / p["r"]
    T4 = np.linalg.inv(J)
    Mb = np.diag([p["m_r"], p["m_r"], p["m_r"] * p["R_r"] ** 2 / 2])
    M = T4.T @ Mb @ T4
    n = p["n_1"] * p["n_2"]
    v = lambda name: np.array([p[f"{name}_{i}"] for i in (1, 2, 3)])
    L, R, kt, ke = v("L"), v("R"), v("kt"), v("ke")
    Mt = np.diag(v("Theta")) + n * M
    A = np.zeros((9, 9))
    A[0:3, 3:6] = np.eye(3)
    A[3:6, 3:6] = -np.linalg.solve(Mt, np.diag(v("B")))
    A[3:6, 6:9] = np.linalg.solve(Mt, np.diag(kt))
    A[6:9, 3:6] = np.diag(-ke / (n * L))
    A[6:9, 6:9] = np.diag(-R / L)
    B = np.zeros((9, 3))
    B[6:9, :] = np.diag(1 / L)
    C = np.zeros((12, 9))
    C[0:9, :] = np.eye(9)
    C[9:12, 3:6] = T4
    D = np.zeros((12, 3))
    return A, B, C, D


def write(out, task, rows):
    with open(os.path.join(out, task + ".txt"), "w") as f:
        for row in rows:
            f.write(" ".join(repr(float(x)) for x in np.ravel(row)) + "\n")


def markov_rows(Ad, Bd, Cd, Dd):
    rows = list(Ad)
    for X in (Dd, Cd @ Bd, Cd @ Ad @ Bd):
        rows += list(X)
    return rows


def ctrb_obsv_numpy(A, B, C):
    """What a SciPy user writes: the rank of [B AB ... A^(n-1)B] (numpy's
    SVD rank with its default tolerance), and the same for the dual."""
    n = A.shape[0]
    blocks, X = [], B
    for _ in range(n):
        blocks.append(X)
        X = A @ X
    Wc = np.hstack(blocks)
    blocks, X = [], C.T
    for _ in range(n):
        blocks.append(X)
        X = A.T @ X
    Wo = np.hstack(blocks)
    return int(np.linalg.matrix_rank(Wc) == n), int(np.linalg.matrix_rank(Wo) == n)


def main():
    out = sys.argv[1]
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 21
    budget = float(sys.argv[3]) if len(sys.argv) > 3 else 5.0
    print(f"SciPy {scipy.__version__} (NumPy {np.__version__}, Python {sys.version.split()[0]})")
    times = open(os.path.join(out, "times.csv"), "w")
    times.write("task,median_s,runs\n")
    results = {}

    def timed(name, task):
        seconds = []
        while len(seconds) < repeats and (len(seconds) < 3 or sum(seconds) < budget):
            start = time.perf_counter()
            results[name] = task()
            seconds.append(time.perf_counter() - start)
        median = float(np.median(seconds))
        times.write(f"{name},{median:.9g},{len(seconds)}\n")
        print(f"  {name:10s} {median:12.3e} s (median of {len(seconds)})")

    timed("model", lambda: kiwi_model("params/ethon.csv"))
    A, B, C, D = results["model"]
    timed("zoh", lambda: scipy.signal.cont2discrete((A, B, C, D), TS, method="zoh"))
    timed("tustin", lambda: scipy.signal.cont2discrete((A, B, C, D), TS, method="bilinear"))
    w = 10.0 ** (-1.0 + 6.0 * np.arange(1000) / 999)

    def freqresp():  # C (jw I - A)^-1 B + D at every w: one batched solve
        X = np.linalg.solve(1j * w[:, None, None] * np.eye(9) - A,
                            np.broadcast_to(B, (w.size, 9, 3)))
        return C @ X + D                      # (1000, 12, 3)
    timed("freqresp", freqresp)
    t = np.arange(100001) * 1e-4
    system = scipy.signal.StateSpace(A, B, C, D)

    def step():  # scipy.signal.lsim per input (step() takes SISO only)
        ys = []
        for j in range(3):
            U = np.zeros((t.size, 3))
            U[:, j] = 1.0
            _, y, _ = scipy.signal.lsim(system, U, t)
            ys.append(y)
        return ys
    timed("step", step)
    Ad, Bd, Cd, Dd, _ = results["zoh"]
    k = np.arange(DSTEPS)
    u = np.column_stack([12.0 * np.sin(2 * np.pi * f * k * TS) for f in FREQUENCY])
    timed("dsteps", lambda: scipy.signal.dlsim((Ad, Bd, Cd, Dd, TS), u)[1])
    models = [results["model"], kiwi_model("params/robotino.csv")]
    timed("ctrb_obsv", lambda: [ctrb_obsv_numpy(m[0], m[1], m[2]) for m in models])
    Q, R = np.eye(9), np.eye(3)

    def lqr():  # K = R^-1 B' S
        S = scipy.linalg.solve_continuous_are(A, B, Q, R)
        return np.linalg.solve(R, B.T @ S), S

    def dlqr():  # K = (R + B' S B)^-1 B' S A
        S = scipy.linalg.solve_discrete_are(Ad, Bd, Q, R)
        return np.linalg.solve(R + Bd.T @ S @ Bd, Bd.T @ S @ Ad), S
    timed("lqr", lqr)
    timed("dlqr", dlqr)
    # SciPy has no margin function: the margin task is Octave's alone

    def bode():  # the freqresp solve, then dB and the unwrapped phase
        H = freqresp()
        return 20.0 * np.log10(np.abs(H)), np.degrees(np.unwrap(np.angle(H), axis=0))
    timed("bode", bode)
    ks = np.arange(BATCH_STEPS)[:, None, None]
    scale = 1.0 + np.arange(ROBOTS)[None, None, :] / ROBOTS
    ub = 12.0 * np.sin(2 * np.pi * np.array(FREQUENCY)[None, :, None] * ks * TS) * scale

    def batch():  # every robot at once: X (robots x 9) per step
        X = np.zeros((ROBOTS, 9))
        for k in range(BATCH_STEPS):
            U = ub[k].T
            Y = X @ Cd.T + U @ Dd.T
            X = X @ Ad.T + U @ Bd.T
        return Y
    timed("batch", batch)
    times.close()

    write(out, "model", list(A) + list(B) + list(C) + list(D))
    write(out, "zoh", markov_rows(*results["zoh"][:4]))
    write(out, "tustin", markov_rows(*results["tustin"][:4]))
    H = results["freqresp"]
    rows = []
    for i in range(12):
        for j in range(3):
            rows += [H[:, i, j].real, H[:, i, j].imag]
    write(out, "freqresp", rows)
    write(out, "step", [y[::100, i] for y in results["step"] for i in range(12)])
    y = results["dsteps"]
    write(out, "dsteps", [y[::KEEP_EVERY, i] for i in range(12)])
    write(out, "ctrb_obsv", results["ctrb_obsv"])
    mag, phase = results["bode"]
    rows = []
    for i in range(12):
        for j in range(3):
            rows += [mag[:, i, j], phase[:, i, j]]
    write(out, "bode", rows)
    write(out, "batch", [results["batch"][:, i] for i in range(12)])
    for name in ("lqr", "dlqr"):
        K, S = results[name]
        write(out, name, list(K) + list(S))


if __name__ == "__main__":
    main()
