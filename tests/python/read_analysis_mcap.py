#!/usr/bin/env python3
"""Reads a gearcm analysis log (JSON messages with JSON Schemas) with the official Python `mcap`
reader and prints what it saw as JSON.

An independent implementation for the dashboards tests: the PyPI package `mcap` (the reference
reader of the MCAP project) and Python's own `json` module. Nothing of gearcm's own code is used.

Usage (the integration test `dashboards::python_reader_reads_analysis_log` runs exactly this):

    $GEARCM_PYTHON tests/python/read_analysis_mcap.py ANALYSIS.mcap

Checks done while reading (any failure raises, so the script exits non-zero):
- a seeking reader with CRC validation reads the summary and every message;
- a streaming reader with CRC validation reads every record from start to end;
- every schema parses as JSON and every message as JSON.

Output: one JSON object with the metadata records, chunk compressions, and per topic the schema
name and encoding, message encoding, channel metadata, the decoded messages and their log times.
"""

import json
import sys

from mcap.reader import make_reader
from mcap.stream_reader import StreamReader


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: read_analysis_mcap.py ANALYSIS.mcap")
    path = sys.argv[1]
    topics = {}
    with open(path, "rb") as f:
        reader = make_reader(f, validate_crcs=True)
        summary = reader.get_summary()
        if summary is None:
            raise SystemExit(f"{path}: no summary section")
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            entry = topics.setdefault(
                channel.topic,
                {
                    "schema_name": schema.name,
                    "schema_encoding": schema.encoding,
                    "schema": json.loads(schema.data),
                    "message_encoding": channel.message_encoding,
                    "channel_metadata": dict(channel.metadata),
                    "messages": [],
                    "log_times_ns": [],
                },
            )
            entry["messages"].append(json.loads(message.data))
            entry["log_times_ns"].append(message.log_time)

    with open(path, "rb") as f:
        records = sum(1 for _ in StreamReader(f, validate_crcs=True).records)

    out = {
        "metadata": metadata,
        "chunk_compressions": sorted({c.compression for c in summary.chunk_indexes}),
        "records_streamed": records,
        "topics": topics,
    }
    json.dump(out, sys.stdout)
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
