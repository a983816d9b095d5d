#!/usr/bin/env python3
"""Opens a bag directory with the `rosbags` library, as a ROS 2 user's tools would, and prints
one JSON document:

- `metadata`: what `rosbags.rosbag2.Reader` parsed from metadata.yaml: version, storage id,
  message count, duration, start, files, per-topic counts, types, QoS and type hashes;
- `files`: per .mcap file, the message count and per-topic counts the independent `mcap`
  reader finds in the file itself (so the two can be compared);
- `decoded`: per topic, how many messages `rosbags.highlevel.AnyReader` (types from the bag's
  own schemas) read and deserialized, and the first error on a topic it could not decode;
- `type_hashes`: per topic, the RIHS01 hash in metadata.yaml, the one rosbags computes from
  the bag's definition, and the one of rosbags' own ROS 2 Jazzy type store where it has the
  type.

  rosbag2_check.py BAG_DIR

Exit 0 when the report could be made, 2 when a package is missing, 1 on any other failure.
"""

import collections
import json
import sys
from pathlib import Path

try:
    from mcap.reader import make_reader
    from rosbags.highlevel import AnyReader
    from rosbags.rosbag2 import Reader
except ImportError as err:  # pragma: no cover - reported by the Rust test
    print(f"missing Python package: {err}", file=sys.stderr)
    sys.exit(2)


def metadata(path):
    """What rosbags' Reader parsed (it refuses a metadata.yaml it cannot read), plus the
    fields it does not expose, read with the YAML library it uses itself."""
    from ruamel.yaml import YAML

    raw = YAML(typ="safe").load(Path(path, "metadata.yaml"))["rosbag2_bagfile_information"]
    with Reader(path) as r:
        return {
            "message_count": r.message_count,
            "duration_ns": r.duration,
            "start_ns": r.start_time,
            "end_ns": r.end_time,
            "ros_distro": r.ros_distro,
            "version": raw["version"],
            "storage": raw["storage_identifier"],
            "files": [f["path"] for f in raw["files"]],
            "relative_file_paths": raw["relative_file_paths"],
            "topics": {
                c.topic: {
                    "type": c.msgtype,
                    "count": c.msgcount,
                    "qos_profiles": len(c.ext.offered_qos_profiles),
                    "serialization_format": c.ext.serialization_format,
                }
                for c in r.connections
            },
        }


def file_counts(path):
    out = {}
    for f in sorted(Path(path).glob("*.mcap")):
        counts = collections.Counter()
        with open(f, "rb") as fh:
            for _schema, channel, _message in make_reader(fh).iter_messages():
                counts[channel.topic] += 1
        out[f.name] = {"count": sum(counts.values()), "topics": dict(counts)}
    return out


def type_hashes(path):
    """Per topic: the hash metadata.yaml and the channel give, the one rosbags computes from
    the bag's own definition (`Typestore.hash_rihs01`), and the one of its ROS 2 Jazzy store
    (its own copies of the standard types) where the type is there."""
    from ruamel.yaml import YAML
    from rosbags.typesys import Stores, get_typestore

    raw = YAML(typ="safe").load(Path(path, "metadata.yaml"))["rosbag2_bagfile_information"]
    ours = {
        t["topic_metadata"]["name"]: t["topic_metadata"]["type_description_hash"]
        for t in raw["topics_with_message_count"]
    }
    jazzy = get_typestore(Stores.ROS2_JAZZY)
    out = {}
    with AnyReader([Path(path)]) as reader:
        for conn in reader.connections:
            entry = {"metadata": ours.get(conn.topic)}
            try:
                entry["rosbags"] = reader.typestore.hash_rihs01(conn.msgtype)
            except Exception as err:  # noqa: BLE001 - reported per topic
                entry["rosbags_error"] = f"{type(err).__name__}: {err}"
            if conn.msgtype in jazzy.fielddefs:
                entry["jazzy"] = jazzy.hash_rihs01(conn.msgtype)
            out[conn.topic] = entry
    return out


def decoded(path):
    counts, errors = collections.Counter(), {}
    with AnyReader([Path(path)]) as reader:
        for conn in reader.connections:
            try:
                for c, _t, raw in reader.messages(connections=[conn]):
                    reader.deserialize(raw, c.msgtype)
                    counts[c.topic] += 1
            except Exception as err:  # noqa: BLE001 - reported per topic
                errors[conn.topic] = f"{type(err).__name__}: {err}"
    return {"counts": dict(counts), "errors": errors}


def main():
    path = sys.argv[1]
    report = {
        "metadata": metadata(path),
        "files": file_counts(path),
        "decoded": decoded(path),
        "type_hashes": type_hashes(path),
    }
    json.dump(report, sys.stdout, indent=1, sort_keys=True)


if __name__ == "__main__":
    main()
