#!/usr/bin/env python3
"""Independent reference for gearcm's spur pair dynamics (src/dynamics).

Solves the same 6-DOF equations as the Rust module (see its docs for the sign conventions)
with scipy's solve_ivp instead of the Newmark scheme, on the scenarios below, and prints
or writes DTE statistics and natural frequencies (numpy eigenvalues).

    python tests/python/dynamics_reference.py crosscheck --out tests/data/dynamics_reference.json
    python tests/python/dynamics_reference.py bench --duration-s 10

Written from the equations, not from the Rust code: the mesh excitations are defined here
again from their docs (sinusoidal closure meshes and the rectangular-wave mesh).
"""

import argparse
import json
import math
import sys
import time

import numpy as np
import scipy
from scipy.integrate import solve_ivp

TAU = 2.0 * math.pi


def seed_000(bearing_damping, zeta, mu):
    """Seed 000 Table 1 pair; pinion inertia 4.66e-3 (the paper's 6.66e-9 is a typo)."""
    alpha = math.radians(20.0)
    rbp = 5e-3 * 22 * math.cos(alpha) / 2
    rbg = 5e-3 * 133 * math.cos(alpha) / 2
    return dict(mp=3.08, mg=147.61, ip=4.66e-3, ig=8.936, rbp=rbp, rbg=rbg,
                kbp=1e10, kbg=1e10, cbp=bearing_damping, cbg=bearing_damping,
                zeta=zeta, mu=mu, s_pitch=rbp * math.tan(alpha))


def sinusoidal_mesh(z, k_mean, k_ripple, te_amp, contact_roll):
    """k = k_mean (1 + k_ripple cos(z theta)), e = te_amp sin(z theta), one contact fixed."""
    def mesh(theta):
        zt = z * theta
        return (k_mean * (1.0 + k_ripple * math.cos(zt)), te_amp * math.sin(zt),
                te_amp * z * math.cos(zt), ((contact_roll, 1.0),))
    return mesh, k_mean, k_mean * (1.0 + abs(k_ripple))


def rectangular_mesh(z, eps, k_single, k_double, rbp, s_start):
    """Double contact for phase u < eps - 1 (two pairs, half load each), single after."""
    pb = TAU * rbp / z

    def mesh(theta):
        c = theta * z / TAU
        u = c - math.floor(c)
        if u < eps - 1.0:
            return (k_double, 0.0, 0.0,
                    ((s_start + pb * u, 0.5), (s_start + pb * (u + 1.0), 0.5)))
        return (k_single, 0.0, 0.0, ((s_start + pb * u, 1.0),))
    mean = (eps - 1.0) * k_double + (2.0 - eps) * k_single
    return mesh, mean, max(k_single, k_double)


def natural_frequencies_hz(p, k):
    m = np.array([p["ip"], p["ig"], p["mp"], p["mg"], p["mp"], p["mg"]])
    g = np.array([p["rbp"], -p["rbg"], 1.0, -1.0, 0.0, 0.0])
    kk = np.diag([0.0, 0.0, p["kbp"], p["kbg"], p["kbp"], p["kbg"]]) + k * np.outer(g, g)
    lam = np.linalg.eigvalsh(kk / np.sqrt(np.outer(m, m)))
    return sorted(float(math.sqrt(max(x, 0.0)) / TAU) for x in lam)


def make_rhs(p, mesh, k_mean, speed_rad_s, load_nm, governor_hz, governor_zeta):
    rbp, rbg = p["rbp"], p["rbg"]
    rho = rbp / rbg
    length = p["s_pitch"] * (rbp + rbg) / rbp
    me = p["ip"] * p["ig"] / (p["ip"] * rbg ** 2 + p["ig"] * rbp ** 2)
    cm = 2.0 * p["zeta"] * math.sqrt(k_mean * me)
    j_eff = p["ip"] + p["ig"] * rho ** 2
    wc = TAU * governor_hz
    kgov, cgov = j_eff * wc * wc, j_eff * 2.0 * governor_zeta * wc
    mu, s_pitch = p["mu"], p["s_pitch"]
    ip, ig, mp, mg = p["ip"], p["ig"], p["mp"], p["mg"]
    kbp, kbg, cbp, cbg = p["kbp"], p["kbg"], p["cbp"], p["cbg"]

    def force(t, s):
        q0, q1, q2, q3 = s[0], s[1], s[2], s[3]
        v0, v1, v2, v3 = s[6], s[7], s[8], s[9]
        theta = speed_rad_s * t + q0
        k, e, slope, contacts = mesh(theta)
        d = rbp * q0 - rbg * q1 + q2 - q3 - e
        dd = rbp * v0 - rbg * v1 + v2 - v3 - slope * (speed_rad_s + v0)
        f = k * d + cm * dd
        if d <= 0.0 or f <= 0.0:
            f = 0.0
        sgn = parm = garm = 0.0
        for roll, share in contacts:
            lam = 1.0 if roll > s_pitch else (-1.0 if roll < s_pitch else 0.0)
            sgn += share * lam
            parm += share * lam * roll
            garm += share * lam * (length - roll)
        return d, f, sgn, parm, garm

    def rhs(t, s):
        q0, q1, q2, q3, q4, q5, v0, v1, v2, v3, v4, v5 = s
        _, f, sgn, parm, garm = force(t, s)
        # Input torque: feed-forward (constant speed) plus governor on the pinion.
        t_in = load_nm * rho - kgov * q0 - cgov * v0
        a0 = (t_in - rbp * f - mu * f * parm) / ip
        a1 = (rbg * f - load_nm + mu * f * garm) / ig
        a2 = (-f - cbp * v2 - kbp * q2) / mp
        a3 = (f - cbg * v3 - kbg * q3) / mg
        a4 = (-mu * f * sgn - cbp * v4 - kbp * q4) / mp
        a5 = (mu * f * sgn - cbg * v5 - kbg * q5) / mg
        return [v0, v1, v2, v3, v4, v5, a0, a1, a2, a3, a4, a5]

    def initial_state():
        k, e, _, _ = mesh(0.0)
        f = load_nm / rbg
        xp, xg = -f / kbp, f / kbg
        phig = (xp - xg - e - f / k) / rbg
        return [0.0, phig, xp, xg, 0.0, 0.0] + [0.0] * 6

    return rhs, force, initial_state, cm


def dte_statistics(x):
    x = np.asarray(x)
    mean = x.mean()
    std = x.std()
    return dict(samples=int(x.size), dte_mean_m=float(mean), dte_std_m=float(std),
                dte_rms_m=float(math.sqrt(np.mean(x * x))),
                dte_sra_m=float(np.mean(np.sqrt(np.abs(x))) ** 2),
                dte_ppv_m=float(x.max() - x.min()),
                dte_kurtosis=float(np.mean(((x - mean) / std) ** 4)),
                contact_lost_fraction=None)


def run(p, mesh_def, speed_rpm, load_nm, duration_s, transient_s, fs, method, rtol, atol,
        governor_hz=5.0, governor_zeta=1.0):
    mesh, k_mean, _ = mesh_def
    w = speed_rpm * TAU / 60.0
    rhs, force, init, cm = make_rhs(p, mesh, k_mean, w, load_nm, governor_hz, governor_zeta)
    n = int(round(duration_s * fs))
    t_eval = np.arange(n + 1) / fs
    start = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, t_eval[-1]), init(), method=method, t_eval=t_eval,
                    rtol=rtol, atol=atol)
    elapsed = time.perf_counter() - start
    if not sol.success:
        raise RuntimeError(sol.message)
    keep = t_eval >= transient_s
    dte = []
    lost = 0
    for t, s in zip(sol.t[keep], sol.y[:, keep].T):
        d, f, *_ = force(t, s)
        dte.append(d)
        lost += f == 0.0
    stats = dte_statistics(dte)
    stats["contact_lost_fraction"] = lost / len(dte)
    return stats, elapsed, sol.nfev, cm


SCENARIOS = {
    # Smooth mesh, no friction: sinusoidal stiffness ripple 20 % and 1 um sinusoidal TE.
    "smooth": dict(mesh="sin", k_mean=1.5e9, k_ripple=0.2, te_amp=1e-6, mu=0.0,
                   speed_rpm=1500.0, load_nm=1000.0),
    # Rectangular single/double contact, contact ratio 1.6, friction 0.05.
    "rectangular_friction": dict(mesh="rect", eps=1.6, k_single=1.2e9, k_double=1.8e9,
                                 mu=0.05, speed_rpm=1500.0, load_nm=1000.0),
    # Mesh frequency (4583 Hz) just above the mesh mode (4338 Hz) with 0.6 um TE: the teeth
    # separate about a fifth of the time.
    "contact_loss": dict(mesh="sin", k_mean=1.5e9, k_ripple=0.0, te_amp=0.6e-6, mu=0.0,
                         speed_rpm=12500.0, load_nm=800.0),
}

BEARING_DAMPING = 1e4
ZETA = 0.07
FS = 50_000.0


def build(name):
    sc = SCENARIOS[name]
    p = seed_000(BEARING_DAMPING, ZETA, sc["mu"])
    if sc["mesh"] == "sin":
        mesh_def = sinusoidal_mesh(22, sc["k_mean"], sc["k_ripple"], sc["te_amp"],
                                   p["s_pitch"])
    else:
        pb = TAU * p["rbp"] / 22
        # Contact path centred on the pitch point.
        s_start = p["s_pitch"] - 0.5 * sc["eps"] * pb
        mesh_def = rectangular_mesh(22, sc["eps"], sc["k_single"], sc["k_double"], p["rbp"],
                                    s_start)
    return sc, p, mesh_def


def crosscheck(out):
    result = dict(
        generated_by="python tests/python/dynamics_reference.py crosscheck --out " + out,
        numpy=np.__version__, scipy=scipy.__version__,
        bearing_damping_n_s_per_m=BEARING_DAMPING, mesh_damping_ratio=ZETA,
        sample_rate_hz=FS, duration_s=0.3, transient_s=0.1,
        solver="solve_ivp DOP853 rtol 1e-10 atol 1e-14",
        natural_frequencies_hz_k1p5e9=natural_frequencies_hz(seed_000(0, 0, 0), 1.5e9),
        scenarios={})
    for name in SCENARIOS:
        sc, p, mesh_def = build(name)
        stats, elapsed, nfev, cm = run(p, mesh_def, sc["speed_rpm"], sc["load_nm"], 0.3, 0.1,
                                       FS, "DOP853", 1e-10, 1e-14)
        stats["mesh_damping_n_s_per_m"] = cm
        result["scenarios"][name] = dict(scenario=sc, statistics=stats)
        print(name, json.dumps(stats), f"{elapsed:.1f} s, {nfev} evaluations", file=sys.stderr)
    with open(out, "w") as fh:
        json.dump(result, fh, indent=2)
        fh.write("\n")


def bench(duration_s, method, rtol, atol):
    sc, p, mesh_def = build("rectangular_friction")
    stats, elapsed, nfev, _ = run(p, mesh_def, sc["speed_rpm"], sc["load_nm"], duration_s,
                                  min(0.1, duration_s / 2), FS, method, rtol, atol)
    print(json.dumps(dict(scenario="rectangular_friction", duration_s=duration_s,
                          sample_rate_hz=FS, method=method, rtol=rtol, atol=atol,
                          wall_time_s=elapsed, evaluations=nfev,
                          realtime_factor=duration_s / elapsed, statistics=stats), indent=2))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("crosscheck")
    c.add_argument("--out", required=True)
    b = sub.add_parser("bench")
    b.add_argument("--duration-s", type=float, default=10.0)
    b.add_argument("--method", default="RK45")
    b.add_argument("--rtol", type=float, default=1e-6)
    b.add_argument("--atol", type=float, default=1e-12)
    args = parser.parse_args()
    if args.cmd == "crosscheck":
        crosscheck(args.out)
    else:
        bench(args.duration_s, args.method, args.rtol, args.atol)


if __name__ == "__main__":
    main()
