#!/usr/bin/env python3
"""Independent check of a bag written by dragline's recorder.

Reads each MCAP file given on the command line with the `mcap` package, decodes every message
from the schemas in the file alone with `mcap_ros2.decoder.DecoderFactory` (no ROS install), and
prints one JSON document on stdout: header, summary statistics, channels, metadata and every
decoded message as plain values. The Rust test compares it with what it recorded.

Exit status: 0 on success, 2 when the `mcap` / `mcap-ros2-support` packages are missing (the
caller reports it), 1 on any other failure.
"""

import json
import sys

try:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
except ImportError as err:  # pragma: no cover - reported by the Rust test
    print(f"missing Python package: {err}", file=sys.stderr)
    sys.exit(2)

try:
    import yaml
except ImportError:  # PyYAML is optional: then the QoS YAML is passed through unparsed
    yaml = None


def plain(value):
    """A decoded ROS 2 message (or field) as JSON-compatible values."""
    if hasattr(value, "__slots__"):
        return {name: plain(getattr(value, name)) for name in value.__slots__}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, (bytes, bytearray)):
        return list(value)
    if hasattr(value, "tolist"):  # numpy arrays
        return value.tolist()
    return value


def check_file(path):
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        summary = reader.get_summary()
        if summary is None:
            raise RuntimeError(f"{path}: no summary section")
        stats = summary.statistics
        channels = []
        for channel in summary.channels.values():
            schema = summary.schemas.get(channel.schema_id)
            qos_text = channel.metadata.get("offered_qos_profiles")
            qos = yaml.safe_load(qos_text) if (yaml and qos_text is not None) else qos_text
            channels.append(
                {
                    "id": channel.id,
                    "topic": channel.topic,
                    "message_encoding": channel.message_encoding,
                    "schema_name": schema.name if schema else None,
                    "schema_encoding": schema.encoding if schema else None,
                    "offered_qos_profiles": qos,
                }
            )
        metadata = [{"name": m.name, "metadata": dict(m.metadata)} for m in reader.iter_metadata()]
        messages = []
        for schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
            messages.append(
                {
                    "topic": channel.topic,
                    "type": schema.name,
                    "sequence": message.sequence,
                    "log_time": message.log_time,
                    "publish_time": message.publish_time,
                    "value": plain(decoded),
                }
            )
        return {
            "path": path,
            "profile": header.profile,
            "library": header.library,
            "statistics": {
                "message_count": stats.message_count,
                "channel_message_counts": {str(k): v for k, v in stats.channel_message_counts.items()},
                "chunk_count": stats.chunk_count,
                "message_start_time": stats.message_start_time,
                "message_end_time": stats.message_end_time,
            },
            "compression": sorted({c.compression for c in summary.chunk_indexes}),
            # Chunks holding only schema/channel records have no message index; count the
            # messages reached through the chunk and message indexes (log-time order).
            "indexed_message_count": sum(1 for _ in reader.iter_messages(log_time_order=True)),
            "chunks_with_message_index": sum(
                1 for c in summary.chunk_indexes if c.message_index_length > 0
            ),
            "channels": channels,
            "metadata": metadata,
            "messages": messages,
        }


def main(argv):
    if len(argv) < 2:
        print("usage: record_check.py FILE.mcap...", file=sys.stderr)
        return 1
    try:
        files = [check_file(p) for p in argv[1:]]
    except Exception as err:  # noqa: BLE001 - any failure is reported to the Rust test
        print(f"record_check.py: {type(err).__name__}: {err}", file=sys.stderr)
        return 1
    json.dump({"files": files}, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
