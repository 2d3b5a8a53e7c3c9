#!/usr/bin/env python3
"""Reads a gearcm MCAP log with the official Python readers and prints what they saw as JSON.

An independent implementation for gearcm's MCAP tests: the PyPI packages `mcap` (the reference
reader of the MCAP project) and `mcap-protobuf-support` (which builds the message class from the
FileDescriptorSet stored in the schema, through Google's `protobuf` runtime). Nothing of
gearcm's own code is used here.

Usage (the integration test `mcap_io::python_reader_reads_gearcm_log` runs exactly this):

    $GEARCM_PYTHON tests/python/read_mcap.py LOG.mcap [--samples] [--proto src/io/gearcm.proto]

Checks done while reading (any failure raises, so the script exits non-zero):
- a seeking reader with CRC validation decodes every message through the schema's descriptor;
- a streaming reader with CRC validation reads every record from start to end (chunk and
  data-section CRCs);
- the summary-section CRC of the footer is recomputed with zlib.crc32 over the summary bytes;
- each decoded message, serialized again by the protobuf runtime, gives the bytes in the file
  (so the samples are packed, as proto3 requires).

With `--proto FILE`, the .proto text is compiled by `protoc` (the one shipped in the PyPI package
`grpcio-tools`) into a FileDescriptorSet, which is compared with the schema data of the log:
`proto.equal` says whether the two descriptor sets are equal as protobuf messages, and
`proto.bytes_equal` whether they are equal byte for byte.

Output: one JSON object with the header, metadata records, chunk compressions, and per topic
the schema, channel metadata, block lengths, first sample indices, log times, and with
`--samples` the samples as IEEE-754 float32 bit patterns (exact).
"""

import json
import os
import struct
import sys
import tempfile
import zlib

from mcap.reader import make_reader
from mcap.stream_reader import StreamReader
from mcap_protobuf.decoder import DecoderFactory

MAGIC_LEN = 8
# Footer record: opcode (1) + length (8) + summary_start (8) + summary_offset_start (8) + crc (4).
FOOTER_LEN = 1 + 8 + 8 + 8 + 4


def summary_crc_ok(path):
    """Recomputes the summary-section CRC stored in the footer (0 means 'not written')."""
    with open(path, "rb") as f:
        data = f.read()
    footer = data[len(data) - MAGIC_LEN - FOOTER_LEN : len(data) - MAGIC_LEN]
    summary_start, _summary_offset_start, stored = struct.unpack("<QQI", footer[9:])
    if summary_start == 0:
        return {"present": False, "stored": stored, "matches": None}
    # The CRC covers the summary section and the footer up to (not including) the CRC field.
    covered = data[summary_start : len(data) - MAGIC_LEN - 4]
    computed = zlib.crc32(covered)
    return {"present": True, "stored": stored, "matches": stored == computed}


def compile_proto(proto_path):
    """The FileDescriptorSet that protoc makes of a .proto file, serialized."""
    from grpc_tools import protoc

    folder, name = os.path.split(os.path.abspath(proto_path))
    with tempfile.TemporaryDirectory() as out:
        target = os.path.join(out, "set.pb")
        status = protoc.main(["protoc", f"-I{folder}", f"--descriptor_set_out={target}", name])
        if status != 0:
            raise SystemExit(f"protoc failed on {proto_path} with status {status}")
        with open(target, "rb") as f:
            return f.read()


def main():
    argv = sys.argv[1:]
    proto_path = None
    if "--proto" in argv:
        at = argv.index("--proto")
        proto_path = argv[at + 1]
        del argv[at : at + 2]
    args = [a for a in argv if not a.startswith("--")]
    want_samples = "--samples" in argv
    if len(args) != 1:
        sys.exit("usage: read_mcap.py LOG.mcap [--samples] [--proto FILE.proto]")
    path = args[0]

    topics = {}
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        summary = reader.get_summary()
        if summary is None:
            raise SystemExit(f"{path}: no summary section")
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        for schema, channel, message, decoded in reader.iter_decoded_messages(
            log_time_order=False
        ):
            entry = topics.setdefault(
                channel.topic,
                {
                    "schema_name": schema.name,
                    "schema_encoding": schema.encoding,
                    "message_encoding": channel.message_encoding,
                    "channel_metadata": dict(channel.metadata),
                    "type_name": decoded.DESCRIPTOR.full_name,
                    "units": [],
                    "sample_rates_hz": [],
                    "block_lens": [],
                    "first_sample_indices": [],
                    "log_times_ns": [],
                    "publish_times_ns": [],
                    "reserialized_equal": True,
                    "samples": 0,
                    "samples_f32_bits": [],
                },
            )
            entry["units"].append(decoded.unit)
            entry["sample_rates_hz"].append(decoded.sample_rate_hz)
            entry["block_lens"].append(len(decoded.samples))
            entry["first_sample_indices"].append(decoded.first_sample_index)
            entry["log_times_ns"].append(message.log_time)
            entry["publish_times_ns"].append(message.publish_time)
            entry["samples"] += len(decoded.samples)
            if decoded.SerializeToString() != message.data:
                entry["reserialized_equal"] = False
            if want_samples:
                # Python floats hold the float32 values exactly; repack them as float32 bits.
                raw = struct.pack(f"<{len(decoded.samples)}f", *decoded.samples)
                entry["samples_f32_bits"].extend(
                    struct.unpack(f"<{len(decoded.samples)}I", raw)
                )
        for entry in topics.values():
            entry["units"] = sorted(set(entry["units"]))
            entry["sample_rates_hz"] = sorted(set(entry["sample_rates_hz"]))

    with open(path, "rb") as f:
        records = sum(1 for _ in StreamReader(f, validate_crcs=True).records)

    proto = None
    if proto_path is not None:
        from google.protobuf.descriptor_pb2 import FileDescriptorSet

        compiled = compile_proto(proto_path)
        datas = [sc.data for sc in summary.schemas.values() if sc.name == "gearcm.VibrationBlock"]
        proto = {
            "schemas": len(datas),
            "equal": all(
                FileDescriptorSet.FromString(d) == FileDescriptorSet.FromString(compiled)
                for d in datas
            ),
            "bytes_equal": all(d == compiled for d in datas),
        }

    stats = summary.statistics
    out = {
        "profile": header.profile,
        "library": header.library,
        "metadata": metadata,
        "chunk_compressions": sorted({c.compression for c in summary.chunk_indexes}),
        "chunk_count": len(summary.chunk_indexes),
        "message_count": stats.message_count if stats else None,
        "records_streamed": records,
        "summary_crc": summary_crc_ok(path),
        "proto": proto,
        "topics": topics,
    }
    json.dump(out, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
