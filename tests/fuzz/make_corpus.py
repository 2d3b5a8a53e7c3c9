"""Writes the MCAP and CSV seeds of the fuzz corpus (tests/fuzz/corpus/), small real files.

    .venv/bin/python tests/fuzz/make_corpus.py

MCAP seeds are written by the official Python writer (`mcap` 1.6.0, tests/python/requirements.txt)
with gearcm's schema (src/io/gearcm.proto compiled by grpcio-tools' protoc): one channel
`/vibration/a` (m/s^2, 1024 Hz) and `/tacho` (V), 3 blocks of 1024 samples each, with zstd
chunks (the writer's default), lz4 chunks, uncompressed chunks, and no chunks. CSV seeds are
small logs in the layouts the reader accepts (comma, semicolon with decimal commas, tab, quoted
names, a BOM). The baseline seed `corpus/baseline/model.json` is gearcm's own output:

    gearcm baseline --model --scenario datasets/scenarios/seed000-healthy.toml --runs 2 \
        --duration-s 1 --out tests/fuzz/corpus/baseline/model.json

The conformance seed is a copy of one file of the MCAP conformance suite (MIT licence, see
../shared/datasets/mcap-conformance/README.md)."""

import math
import os
import struct
import subprocess
import sys
import tempfile

from mcap.writer import CompressionType, Writer

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
OUT = os.path.join(HERE, "corpus")


def descriptor_set():
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "d.pb")
        subprocess.run(
            [sys.executable, "-m", "grpc_tools.protoc", "-I", os.path.join(ROOT, "src/io"),
             "--descriptor_set_out=" + out, "gearcm.proto"],
            check=True,
        )
        return open(out, "rb").read()


def varint(n):
    out = bytearray()
    while True:
        b = n & 0x7F
        n >>= 7
        if n:
            out.append(b | 0x80)
        else:
            out.append(b)
            return bytes(out)


def block(first, fs, unit, samples):
    """A gearcm.VibrationBlock, protobuf-encoded (fields 1 to 4, samples packed)."""
    packed = b"".join(struct.pack("<f", s) for s in samples)
    u = unit.encode()
    return (b"\x08" + varint(first) + b"\x11" + struct.pack("<d", fs)
            + b"\x1a" + varint(len(u)) + u + b"\x22" + varint(len(packed)) + packed)


def write_mcap(name, compression, chunked):
    fs = 1024.0
    with open(os.path.join(OUT, "mcap", name), "wb") as f:
        w = Writer(f, compression=compression, use_chunking=chunked)
        w.start(profile="", library="gearcm fuzz corpus")
        sid = w.register_schema("gearcm.VibrationBlock", "protobuf", descriptor_set())
        chans = [
            (w.register_channel("/vibration/a", "protobuf", sid,
                                {"unit": "m/s^2", "sample_rate_hz": "1024"}), "m/s^2"),
            (w.register_channel("/tacho", "protobuf", sid,
                                {"unit": "V", "sample_rate_hz": "1024"}), "V"),
        ]
        w.add_metadata("gearcm", {"label": "healthy", "seed": "1", "gear": "name = \"p\"\n",
                                  "gearcm_version": "0.1.0"})
        for k in range(3):
            first = k * 1024
            for c, (cid, unit) in enumerate(chans):
                xs = [round(math.sin(2 * math.pi * 50 * (first + i) / fs), 2) if c == 0
                      else (5.0 if (first + i) % 41 == 0 else 0.0) for i in range(1024)]
                t = first * 1_000_000_000 // 1024
                w.add_message(cid, log_time=t, data=block(first, fs, unit, xs), publish_time=t,
                              sequence=k)
        w.finish()


def write_csv():
    d = os.path.join(OUT, "csv")
    rows = [(math.sin(2 * math.pi * 50 * n / 1000), 0.5 * math.cos(2 * math.pi * 50 * n / 1000))
            for n in range(200)]
    with open(os.path.join(d, "comma.csv"), "w") as f:
        f.write("a,b\n" + "".join(f"{x:.6f},{y:.6f}\n" for x, y in rows))
    with open(os.path.join(d, "semicolon.csv"), "w") as f:
        f.write("a;b\n" + "".join(f"{x:.6f};{y:.6f}\n".replace(".", ",") for x, y in rows))
    with open(os.path.join(d, "tab-quoted.csv"), "w") as f:
        f.write('"sensor 1"\t"sensor, 2"\n' + "".join(f"{x:.6f}\t{y:.6f}\n" for x, y in rows))
    with open(os.path.join(d, "bom-flawed.csv"), "wb") as f:
        body = "x,y\n" + "".join(f"{x:.6f},{'nan' if i % 17 == 0 else 'oops' if i % 23 == 0 else y}\n"
                                  for i, (x, y) in enumerate(rows))
        f.write(b"\xef\xbb\xbf" + body.encode())


if __name__ == "__main__":
    write_mcap("zstd.mcap", CompressionType.ZSTD, True)
    write_mcap("lz4.mcap", CompressionType.LZ4, True)
    write_mcap("uncompressed.mcap", CompressionType.NONE, True)
    write_mcap("unchunked.mcap", CompressionType.NONE, False)
    write_csv()
