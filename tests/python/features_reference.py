#!/usr/bin/env python3
"""Independent reference for gearcm's time-domain features and Welch spectrum.

Generates the committed test signals (seeded, deterministic) and computes, with numpy and
scipy only, the time-domain features and the Welch PSD and amplitude spectrum of each. The
Rust test `tests/integration/features.rs` reads both files and compares.

Run from the repository root (versions pinned in tests/python/requirements.txt):

    python3 tests/python/features_reference.py

Writes tests/data/features/<name>.f64 (raw little-endian float64 samples) and
tests/data/features/reference.json. The latter also holds, under "gear_windows", the full
feature set of the gear signal per window from the numpy/scipy re-implementation in
features_bench.py (imported from this folder).

Definitions (gearcm docs, features module; FM0/FM4/NA4 after Stewart 1977 and Zakrajsek 1993):
  rms = sqrt(mean x^2); sra = mean(sqrt|x|)^2; ppv = max - min; peak = max|x|;
  crest = peak/rms; kurtosis = scipy.stats.kurtosis(x, fisher=False, bias=True);
  skewness = scipy.stats.skew(x, bias=True); shape = rms/mean|x|; impulse = peak/mean|x|;
  clearance = peak/sra; std = np.std(x) (ddof 0). Non-finite samples are dropped first.
Welch: scipy.signal.welch(x, fs=fs, window="hann", nperseg=M, noverlap=M//2,
  detrend="constant", return_onesided=True, scaling="density", average="mean") for the PSD,
  and the same call with scaling="spectrum" for the power spectrum P, whose peak amplitude is
  sqrt(c_k P_k) with c_k = 2 except at DC and Nyquist (c = 1).
"""

import json
import os
import sys

import numpy as np
import scipy
import scipy.signal
import scipy.stats

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.normpath(os.path.join(HERE, "..", "data", "features"))
SEED = 20240604
FS = 20480.0

# Gear signal kinematics (also used by the Rust tests and the benchmarks).
PINION_HZ = 25.0
PINION_TEETH = 22
GEAR_TEETH = 133


def gear_signal(rng, n):
    """Mesh harmonics with pinion and gear amplitude modulation, a once-per-rev impulse and noise."""
    t = np.arange(n) / FS
    f_m = PINION_TEETH * PINION_HZ
    f_g = PINION_HZ * PINION_TEETH / GEAR_TEETH
    mod = (1.0 + 0.2 * np.cos(2 * np.pi * PINION_HZ * t + 0.3)) * (
        1.0 + 0.1 * np.cos(2 * np.pi * f_g * t + 1.1)
    )
    x = np.zeros(n)
    for h, a in ((1, 1.0), (2, 0.5), (3, 0.25)):
        x += a * mod * np.cos(2 * np.pi * h * f_m * t + 0.7 * h)
    # Impulse once per pinion revolution: a decaying 3 kHz ring (a local tooth fault).
    phase = (t * PINION_HZ) % 1.0
    tau = phase / PINION_HZ
    x += 0.8 * np.exp(-tau * 400.0) * np.sin(2 * np.pi * 3000.0 * tau)
    x += 0.1 * rng.standard_normal(n) + 0.3
    return x


def signals():
    rng = np.random.default_rng(SEED)
    out = {}
    out["noise"] = (rng.standard_normal(32768), 2048)
    out["gear"] = (gear_signal(rng, 65536), 4096)
    t = np.arange(16384) / FS
    out["offset"] = (1.0e3 + np.sin(2 * np.pi * 125.0 * t) + 0.01 * rng.standard_normal(16384), 1024)
    gaps = rng.standard_normal(8192)
    idx = rng.choice(8192, size=40, replace=False)
    gaps[idx[:20]] = np.nan
    gaps[idx[20:30]] = np.inf
    gaps[idx[30:]] = -np.inf
    out["gaps"] = (gaps, None)
    return out


def time_features(x):
    finite = np.isfinite(x)
    y = x[finite]
    rms = float(np.sqrt(np.mean(y * y)))
    mean_abs = float(np.mean(np.abs(y)))
    sra = float(np.mean(np.sqrt(np.abs(y))) ** 2)
    peak = float(np.max(np.abs(y)))
    return {
        "samples_used": int(y.size),
        "nonfinite_count": int(x.size - y.size),
        "mean": float(np.mean(y)),
        "std": float(np.std(y)),
        "rms": rms,
        "sra": sra,
        "ppv": float(np.ptp(y)),
        "peak": peak,
        "crest_factor": peak / rms,
        "kurtosis": float(scipy.stats.kurtosis(y, fisher=False, bias=True)),
        "skewness": float(scipy.stats.skew(y, bias=True)),
        "shape_factor": rms / mean_abs,
        "impulse_factor": peak / mean_abs,
        "clearance_factor": peak / sra,
    }


def welch(x, m):
    common = dict(fs=FS, window="hann", nperseg=m, noverlap=m // 2, detrend="constant",
                  return_onesided=True, average="mean")
    f, psd = scipy.signal.welch(x, scaling="density", **common)
    _, pspec = scipy.signal.welch(x, scaling="spectrum", **common)
    c = np.full(pspec.shape, 2.0)
    c[0] = 1.0
    if m % 2 == 0:
        c[-1] = 1.0
    return {
        "nperseg": m,
        "noverlap": m // 2,
        "frequency_step_hz": float(f[1] - f[0]),
        "psd": psd.tolist(),
        "amplitude": np.sqrt(c * pspec).tolist(),
    }


def main():
    os.makedirs(DATA, exist_ok=True)
    ref = {
        "generator": "tests/python/features_reference.py",
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "python": sys.version.split()[0],
        "seed": SEED,
        "sample_rate_hz": FS,
        "gear": {"pinion_hz": PINION_HZ, "pinion_teeth": PINION_TEETH, "gear_teeth": GEAR_TEETH},
        "signals": {},
    }
    for name, (x, m) in signals().items():
        path = os.path.join(DATA, name + ".f64")
        x.astype("<f8").tofile(path)
        entry = {"file": name + ".f64", "samples": int(x.size), "time": time_features(x)}
        if m is not None:
            entry["welch"] = welch(x, m)
        ref["signals"][name] = entry
    # The full feature set of the gear signal, window by window, from the numpy/scipy
    # re-implementation in features_bench.py (constant pinion speed, 22/133 teeth, windows of
    # 16,384 samples, NA4/NB4 accumulated over the four windows).
    from features_bench import WINDOW, Run, full_set

    gear = np.fromfile(os.path.join(DATA, "gear.f64"), dtype="<f8")
    run = Run()
    ref["gear_windows"] = {
        "window_len": WINDOW,
        "windows": [
            {k: (v if isinstance(v, int) else float(v)) for k, v in full_set(w, run).items()}
            for w in (gear[i * WINDOW:(i + 1) * WINDOW] for i in range(gear.size // WINDOW))
        ],
    }
    with open(os.path.join(DATA, "reference.json"), "w") as fh:
        json.dump(ref, fh, indent=1)
        fh.write("\n")


if __name__ == "__main__":
    main()
