"""Independent view of a bag's chunks for tests/bag_damage.rs: for every chunk the summary's
chunk index lists, its start offset, whether it passes its CRC, and how many messages it holds,
with the Python `mcap` package's own chunk decoder. Prints one JSON object on stdout.

Usage: python3 bag_damage_check.py BAG.mcap
"""

import io
import json
import sys

try:
    from mcap.reader import make_reader
    from mcap.records import Chunk, Message
    from mcap.stream_reader import StreamReader, breakup_chunk
except ImportError as err:  # pragma: no cover - reported to the Rust test
    print(json.dumps({"missing": str(err)}))
    sys.exit(0)


def main(path):
    with open(path, "rb") as f:
        data = f.read()
    summary = make_reader(io.BytesIO(data)).get_summary()
    chunks = []
    for index in summary.chunk_indexes if summary else []:
        start = index.chunk_start_offset
        record = data[start:start + index.chunk_length]
        entry = {"offset": start, "ok": False, "messages": None}
        try:
            stream = StreamReader(io.BytesIO(record), skip_magic=True, emit_chunks=True)
            chunk = next(r for r in stream.records if isinstance(r, Chunk))
            inner = breakup_chunk(chunk, validate_crc=True)
            entry["messages"] = sum(1 for r in inner if isinstance(r, Message))
            entry["ok"] = True
        except Exception as err:  # noqa: BLE001 - any failure is a damaged chunk
            entry["error"] = type(err).__name__
        chunks.append(entry)
    total = summary.statistics.message_count if summary and summary.statistics else None
    print(json.dumps({"chunks": chunks, "message_count": total}))


if __name__ == "__main__":
    main(sys.argv[1])
