#!/usr/bin/env python3
"""numpy/scipy reference timing for gearcm's feature extraction (same work, same data).

Mirrors tests/benches/features.rs on tests/data/features/gear.f64 (written by
features_reference.py): the time-domain set over the whole 65,536-sample signal, and the full
set over its four windows of 16,384 samples (time domain; scipy.signal.welch with Hann,
8,192-sample segments, 50 % overlap; Hann-interpolated reading of shaft orders 1-3, mesh
harmonics 1-3 and six pinion sidebands each side; envelope spectrum of the band
f_m +- 6.5 f_p; pinion and gear TSA with Keys cubic resampling, regular/residual/difference
by bin zeroing, FM0, FM4, M6A, M8A, NA4, NB4, energy ratio, sideband index and level
factor). Constant pinion speed 25 Hz, 22/133 teeth. One thread, vectorised numpy throughout.

Run from the repository root, in the same session as `cargo bench --bench features`:

    python3 tests/python/features_bench.py

Prints one JSON object: samples per second (median of the repeats) for each set, and a few
feature values of the first window to check that the work matches the Rust extractor.
"""

import os

for var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[var] = "1"

import json  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402
import scipy.signal  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.normpath(os.path.join(HERE, "..", "data", "features"))
FS = 20480.0
WINDOW = 16384
SEG = 8192
F_P = 25.0
Z_P, Z_G = 22, 133
SIDEBANDS = 6
SHAFT_ORDERS = 3


def time_set(x):
    finite = np.isfinite(x)
    if not finite.all():
        x = x[finite]
    n = x.size
    mean = x.sum() / n
    a = np.abs(x)
    rms = np.sqrt(np.dot(x, x) / n)
    mean_abs = a.sum() / n
    sra = (np.sqrt(a).sum() / n) ** 2
    mn, mx = x.min(), x.max()
    peak = max(abs(mn), abs(mx))
    d = x - mean
    d2 = d * d
    s2 = d2.sum()
    s3 = np.dot(d2, d)
    s4 = np.dot(d2, d2)
    return {
        "rms": rms, "sra": sra, "ppv": mx - mn, "peak": peak, "crest_factor": peak / rms,
        "kurtosis": n * s4 / s2 ** 2, "skewness": np.sqrt(n) * s3 / s2 ** 1.5,
        "shape_factor": rms / mean_abs, "impulse_factor": peak / mean_abs,
        "clearance_factor": peak / sra,
    }


def hann_peaks(amp, df, freqs, radius=1):
    """Vectorised Hann two-bin interpolation (Grandke 1983), as gearcm::spectrum::hann_peak."""
    last = amp.size - 1
    nominal = np.rint(freqs / df).astype(int)
    offs = np.arange(-radius, radius + 1)
    cand = np.clip(nominal[:, None] + offs[None, :], 0, last)
    k = cand[np.arange(cand.shape[0]), np.argmax(amp[cand], axis=1)]
    ak = amp[k]
    left = np.where(k > 0, amp[np.maximum(k - 1, 0)], 0.0)
    right = np.where(k < last, amp[np.minimum(k + 1, last)], 0.0)
    sign = np.where(right >= left, 1.0, -1.0)
    alpha = np.maximum(left, right) / ak
    delta = np.clip((2 * alpha - 1) / (alpha + 1), 0.0, 0.5) * sign
    pd = np.pi * delta
    with np.errstate(invalid="ignore", divide="ignore"):
        w = np.where(np.abs(delta) < 1e-9, 1.0, np.abs(np.sin(pd) / (pd * (1 - delta ** 2))))
    return (k + delta) * df, ak / w


def keys_tsa(x, pulses, L):
    t_last = (x.size - 1) / FS
    p0, p1 = pulses[:-1], pulses[1:]
    ok = (p0 >= 0) & (p1 <= t_last)
    p0, p1 = p0[ok], p1[ok]
    u = (p0 * FS)[:, None] + np.arange(L)[None, :] * ((p1 - p0) * FS / L)[:, None]
    i = np.floor(u)
    mu = u - i
    i = i.astype(int)
    n = x.size
    mu2 = mu * mu
    mu3 = mu2 * mu
    taps = (
        x[np.clip(i - 1, 0, n - 1)] * (-mu3 + 2 * mu2 - mu)
        + x[np.clip(i, 0, n - 1)] * (3 * mu3 - 5 * mu2 + 2)
        + x[np.clip(i + 1, 0, n - 1)] * (-3 * mu3 + 4 * mu2 + mu)
        + x[np.clip(i + 2, 0, n - 1)] * (mu3 - mu2)
    ) * 0.5
    revs = taps[np.isfinite(taps).all(axis=1)]
    return revs.mean(axis=0), revs.shape[0]


def even_moments(d):
    e = d - d.mean()
    e2 = e * e
    e4 = e2 * e2
    var = e2.mean()
    m4 = e4.mean()
    return var, m4, m4 / var ** 2, (e4 * e2).mean() / var ** 3, (e4 * e4).mean() / var ** 4


def shaft_metrics(tsa, z):
    L = tsa.size
    X = np.fft.rfft(tsa)
    k = np.arange(X.size)
    regular = ((k >= 1) & (k <= SHAFT_ORDERS)) | ((k > 0) & (k % z == 0))
    h = np.maximum(np.rint(k / z), 1)
    side = (k > 0) & (np.abs(k - h * z) == 1)
    side &= ~regular
    g = np.fft.irfft(np.where(regular, X, 0), L)
    r = tsa - X[0].real / L - g  # = irfft of the non-regular bins without DC
    d = r - np.fft.irfft(np.where(side, X, 0), L)
    amp = 2 * np.abs(X) / L
    std = tsa.std()
    mesh = np.arange(z, X.size, z)
    fm0 = np.ptp(tsa) / amp[mesh].sum()
    dv, dm4, fm4, m6a, m8a = even_moments(d)
    rv, rm4, _, _, _ = even_moments(r)
    er = np.sqrt(dv) / np.sqrt(np.mean(g * g))
    si = [(amp[hh * z - 1] + amp[hh * z + 1]) / 2 for hh in (1, 2, 3)]
    slf = [(amp[hh * z - 1] + amp[hh * z + 1]) / std for hh in (1, 2, 3)]
    band = (k >= max(z - SIDEBANDS, 1)) & (k <= z + SIDEBANDS)
    b = np.fft.irfft(np.where(band, X, 0), L)
    q = np.fft.irfft(np.where(band, -1j * X, 0), L)
    ev, em4, _, _, _ = even_moments(np.hypot(b, q))
    return dict(fm0=fm0, fm4=fm4, m6a=m6a, m8a=m8a, er=er, rv=rv, rm4=rm4, ev=ev, em4=em4,
                si=si, slf=slf, rms=np.sqrt(np.mean(tsa * tsa)))


class Run:
    def __init__(self):
        self.sums = {}

    def na4(self, key, var, m4):
        s, n = self.sums.get(key, (0.0, 0))
        s, n = s + var, n + 1
        self.sums[key] = (s, n)
        return m4 / (s / n) ** 2


def full_set(w, run):
    out = dict(time_set(w))
    f, psd = scipy.signal.welch(w, fs=FS, window="hann", nperseg=SEG, noverlap=SEG // 2)
    win = scipy.signal.get_window("hann", SEG)
    c = np.full(psd.size, 2.0)
    c[0] = c[-1] = 1.0
    amp = np.sqrt(c * psd * FS * np.dot(win, win)) / win.sum()
    df = f[1] - f[0]
    f_m = Z_P * F_P
    f_g = F_P * Z_P / Z_G
    ks = np.arange(1, SIDEBANDS + 1)
    freqs = [F_P * np.arange(1, 4), f_m * np.arange(1, 4)]
    for hh in (1, 2, 3):
        freqs.append(hh * f_m + np.concatenate([-ks, ks]) * F_P)
    fr, am = hann_peaks(amp, df, np.concatenate(freqs))
    out["shaft_amplitude_o1"] = am[0]
    for i in range(3):
        out["mesh_amplitude_h%d" % (i + 1)] = am[3 + i]
        out["mesh_frequency_h%d_hz" % (i + 1)] = fr[3 + i]
        out["ser_h%d" % (i + 1)] = am[6 + 12 * i: 18 + 12 * i].sum() / am[3 + i]
    # Envelope spectrum of the band f_m +- 6.5 f_p (complex base band, Hann, peak amplitude).
    n = w.size
    X = np.fft.rfft(w)
    dfw = FS / n
    half = (SIDEBANDS + 0.5) * F_P
    k_lo = max(int(np.ceil((f_m - half) / dfw)), 1)
    k_hi = min(int(np.floor((f_m + half) / dfw)), (n + 1) // 2 - 1)
    width = k_hi - k_lo + 1
    L = max(1 << int(np.ceil(np.log2(4 * width))), 16)
    kc = (k_lo + k_hi) // 2
    z = np.zeros(L, complex)
    z[(np.arange(k_lo, k_hi + 1) - kc) % L] = X[k_lo:k_hi + 1] * (2.0 / n)
    e = np.abs(np.fft.ifft(z) * L)
    hw = scipy.signal.get_window("hann", L)
    E = np.fft.rfft((e - e.mean()) * hw)
    eamp = 2 * np.abs(E) / hw.sum()
    _, ea = hann_peaks(eamp, dfw, np.array([F_P, 2 * F_P, 3 * F_P, f_g, 2 * f_g, 3 * f_g]))
    out["envelope_mean"] = e.mean()
    out["envelope_amplitude_o1"] = ea[0]
    out["envelope_amplitude_gear_o1"] = ea[3]
    # Pinion and gear TSA.
    t_last = (n - 1) / FS
    pulses = np.arange(int(np.floor(t_last * F_P)) + 1) / F_P
    ratio = Z_G / Z_P
    pg = np.arange(0, pulses.size - 1 + 1e-12, ratio)
    i = np.minimum(np.floor(pg).astype(int), pulses.size - 2)
    gear_pulses = pulses[i] + (pg - i) * (pulses[i + 1] - pulses[i])
    for name, shaft_hz, p, zz in (("", F_P, pulses, Z_P), ("_gear", f_g, gear_pulses, Z_G)):
        Lt = max(1 << int(np.ceil(np.log2(np.ceil(FS / shaft_hz)))), 16)
        tsa, k = keys_tsa(w, p, Lt)
        m = shaft_metrics(tsa, zz)
        out["fm4" + name] = m["fm4"]
        out["fm0" + name] = m["fm0"]
        out["m6a" + name] = m["m6a"]
        out["m8a" + name] = m["m8a"]
        out["energy_ratio" + name] = m["er"]
        out["residual_variance" + name] = m["rv"]
        out["sideband_index_h1" if not name else "sideband_index_gear_h1"] = m["si"][0]
        out["sideband_level_factor_h1" if not name else "sideband_level_factor_gear_h1"] = m["slf"][0]
        out["tsa_rms" + name] = m["rms"]
        out["na4" + name] = run.na4("r" + name, m["rv"], m["rm4"])
        out["nb4" + name] = run.na4("e" + name, m["ev"], m["em4"])
        out["tsa_revolutions" + name] = k
    return out


def median_rate(fn, samples, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return samples / float(np.median(times))


def main():
    x = np.fromfile(os.path.join(DATA, "gear.f64"), dtype="<f8")
    windows = [x[i * WINDOW:(i + 1) * WINDOW] for i in range(x.size // WINDOW)]

    def full():
        run = Run()
        return [full_set(w, run) for w in windows]

    first = full()[0]
    result = {
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "samples": int(x.size),
        "time_stats_samples_per_s": median_rate(lambda: time_set(x), x.size, 2000),
        "full_set_samples_per_s": median_rate(full, x.size, 100),
        "first_window": {k: (v if isinstance(v, int) else float(v)) for k, v in first.items()},
    }
    print(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
