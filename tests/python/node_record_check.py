#!/usr/bin/env python3
"""Reads the node's bag files back with the independent Python readers and prints one JSON
document: per file its header profile, summary statistics, chunk compression, channels with
their schemas, metadata records and every message decoded from the schemas in the file alone
(`mcap_ros2.decoder.DecoderFactory` for `ros2msg` schemas; for `ros2idl` ones, which it does
not read, the `rosbags` IDL parser and CDR deserializer; no ROS installation), as canonical
plain values (see
`canonical`, shared with node_record_peer.py so both sides compare equal).

  node_record_check.py FILE.mcap...            files with a summary (a finished bag)
  node_record_check.py --recover FILE.mcap...  read each file front to back, stopping at a
                                               truncated tail (a bag left by kill -9)

Exit 0 on success, 2 when `mcap` / `mcap-ros2-support` are missing, 1 on any other failure.
"""

import dataclasses
import json
import math
import sys

try:
    from mcap.reader import make_reader
    from mcap.records import Channel, Message, Metadata, Schema
    from mcap.stream_reader import StreamReader
    from mcap_ros2.decoder import DecoderFactory
except ImportError as err:  # pragma: no cover - reported by the Rust test
    print(f"missing Python package: {err}", file=sys.stderr)
    sys.exit(2)


def canonical(value):
    """A decoded message as JSON values: structs as dicts in field order, byte strings and
    arrays as lists of ints or floats. Works on mcap_ros2 messages (slots), rosbags messages and
    Cyclone DDS IdlStruct dataclasses alike. A float that is not finite becomes its repr
    ("nan", "inf", "-inf")."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        # (rosbags' classes carry their type name as a field `__msgtype__`.)
        return {f.name: canonical(getattr(value, f.name)) for f in dataclasses.fields(value)
                if not f.name.startswith("__")}
    if hasattr(value, "__slots__") and not isinstance(value, (str, bytes)):
        return {name: canonical(getattr(value, name)) for name in value.__slots__}
    if isinstance(value, (bytes, bytearray)):
        return list(value)
    if isinstance(value, (list, tuple)):
        return [canonical(v) for v in value]
    if hasattr(value, "tolist"):  # numpy arrays
        return [canonical(v) for v in value.tolist()]
    if isinstance(value, float) and not math.isfinite(value):
        # JSON has no NaN or infinity (a state without a certificate has NaN smallest omega^2).
        return repr(value)
    return value


SEPARATOR = "=" * 80


def idl_decoder(schema):
    """Decodes messages of a `ros2idl` schema (sections of 80 `=`, `IDL: pkg/sub/Type`, IDL)."""
    from rosbags.typesys import Stores, get_typestore, get_types_from_idl

    store = get_typestore(Stores.EMPTY)
    types = {}
    for section in schema.data.decode().split(SEPARATOR + "\n")[1:]:
        types.update(get_types_from_idl(section.split("\n", 1)[1]))
    store.register(types)
    return lambda data: store.deserialize_cdr(data, schema.name)


def decoder_for(factory, channel, schema):
    if schema.encoding == "ros2idl":
        return idl_decoder(schema)
    decoder = factory.decoder_for(channel.message_encoding, schema)
    if decoder is None:
        raise RuntimeError(f"{channel.topic}: no decoder for {schema.encoding} / {channel.message_encoding}")
    return decoder


def message_entry(schema, channel, message, decoded):
    return {
        "topic": channel.topic,
        "type": schema.name,
        "sequence": message.sequence,
        "log_time": message.log_time,
        "publish_time": message.publish_time,
        "value": canonical(decoded),
    }


def read_finished(path):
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
            channels.append({
                "topic": channel.topic,
                "message_encoding": channel.message_encoding,
                "schema_name": schema.name if schema else None,
                "schema_encoding": schema.encoding if schema else None,
                "has_qos": "offered_qos_profiles" in channel.metadata,
            })
        metadata = [{"name": m.name, "metadata": dict(m.metadata)} for m in reader.iter_metadata()]
        factory, decoders = DecoderFactory(), {}
        messages = []
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            if channel.id not in decoders:
                decoders[channel.id] = decoder_for(factory, channel, schema)
            messages.append(message_entry(schema, channel, message, decoders[channel.id](message.data)))
        return {
            "path": path,
            "summary": True,
            "profile": header.profile,
            "statistics": {
                "message_count": stats.message_count,
                "chunk_count": stats.chunk_count,
                "message_start_time": stats.message_start_time,
                "message_end_time": stats.message_end_time,
            },
            "compression": sorted({c.compression for c in summary.chunk_indexes}),
            "channels": channels,
            "metadata": metadata,
            "messages": messages,
        }


def read_recovering(path):
    """Front to back through the records; a truncated or damaged tail ends the file."""
    factory = DecoderFactory()
    schemas, channels, decoders = {}, {}, {}
    messages, metadata = [], []
    stop = None
    with open(path, "rb") as f:
        try:
            for record in StreamReader(f, skip_magic=False, emit_chunks=False).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                elif isinstance(record, Metadata):
                    metadata.append({"name": record.name, "metadata": dict(record.metadata)})
                elif isinstance(record, Message):
                    channel = channels[record.channel_id]
                    schema = schemas[channel.schema_id]
                    if channel.id not in decoders:
                        decoders[channel.id] = decoder_for(factory, channel, schema)
                    decoded = decoders[channel.id](record.data)
                    messages.append(message_entry(schema, channel, record, decoded))
        except Exception as err:  # noqa: BLE001 - the cut end of a killed recording
            stop = f"{type(err).__name__}: {err}"
    return {"path": path, "summary": False, "stopped_by": stop,
            "channels": [{"topic": c.topic, "schema_name": schemas[c.schema_id].name}
                         for c in channels.values()],
            "metadata": metadata, "messages": messages}


def main(argv):
    recover = "--recover" in argv
    paths = [a for a in argv[1:] if a != "--recover"]
    if not paths:
        print("usage: node_record_check.py [--recover] FILE.mcap...", file=sys.stderr)
        return 1
    try:
        files = [(read_recovering if recover else read_finished)(p) for p in paths]
    except Exception as err:  # noqa: BLE001 - any failure is reported to the Rust test
        print(f"node_record_check.py: {type(err).__name__}: {err}", file=sys.stderr)
        return 1
    json.dump({"files": files}, sys.stdout)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
