#!/usr/bin/env python3
"""Writes tests/data/features_cli/tone.csv.gz, the committed input of the `gearcm features` CSV
tests (tests/integration/features_cli.rs). Standard library only, deterministic (gzip mtime 0).

Call (from the repository root): python3 tests/python/make_features_cli_csv.py

Layout: 2,500 rows sampled at FS = 1,000 Hz (2.5 s: two full 1 s windows, the last 0.5 s is a
short window the command must drop), header `tone,flawed`.
- `tone`: A sin(2 pi F t) with A = 2, F = 50 Hz: 50 whole periods per 1 s window, so the RMS of
  a window is A / sqrt(2) exactly (up to the 17-digit decimal rounding of the cells).
- `flawed`: the same tone, but rows 10, 20 and 30 (t = 0.01, 0.02, 0.03 s, where the tone is
  zero) hold `nan`, `inf` and `oops` (unparsable): three non-finite samples in window 0, whose
  RMS over the remaining N - 3 = 997 samples is A / sqrt(2) * sqrt(1000 / 997).
"""
import gzip, io, math, pathlib

FS, F, A, ROWS = 1000.0, 50.0, 2.0, 2500
BAD = {10: "nan", 20: "inf", 30: "oops"}

out = io.StringIO()
out.write("tone,flawed\n")
for n in range(ROWS):
    x = A * math.sin(2.0 * math.pi * F * n / FS)
    out.write(f"{x!r},{BAD.get(n, repr(x))}\n")
path = pathlib.Path(__file__).resolve().parents[1] / "data" / "features_cli" / "tone.csv.gz"
with open(path, "wb") as raw:
    with gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=0) as gz:
        gz.write(out.getvalue().encode())
print(path)
