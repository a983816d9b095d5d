#!/usr/bin/env python3
"""Check the Rust message types against ROS 2's own interface parser.

Used by tests/msg_definitions.rs. Input (argv[1], JSON, written by the Rust test):

    {"package_dir": ".../msg",
     "types": [{"type_name": "std_msgs/msg/Header", "definition": "...", "fields": [["stamp", "builtin_interfaces/Time"], ...]}, ...]}

For every type this script
  * parses every part of its rosbag2-style definition() text with rosidl_adapter.parser
    (root text, then one part per "MSG: pkg/Type" after a line of 80 '='), and checks that the
    definition is self-contained (every nested type it mentions has a part);
  * for dragline_msgs types, parses the package's own msg/*.msg and srv/*.srv files instead of
    trusting the embedded text, and checks the embedded text is the file's text;
  * compares the Rust field list (names, types, order) with rosidl's;
  * builds a sample value with distinct contents in every field and encodes it as little-endian
    CDR with an encoder written here from rosidl's field list alone (independent of the Rust
    serde code), so the Rust side can check that it decodes those bytes to the same values and
    encodes the values back to the same bytes.
It also converts the dragline_msgs package to IDL and parses the IDL (what colcon's
rosidl_generate_interfaces does first), when the `em` module (python3-empy) is present.

Output (stdout, JSON): {"parser": "...", "idl": "ok" | "skipped: ..." | "error: ...",
"types": {type_name: {"errors": [...], "rosidl_fields": [...], "sample": {...}, "cdr_hex": "..."}}}
Exit status 3 when rosidl_adapter cannot be imported, so the caller can say exactly that.
"""

import json
import os
import pathlib
import struct
import sys
import tempfile


def import_rosidl():
    try:
        import rosidl_adapter.parser as parser  # noqa: F401
        return parser
    except ImportError:
        pass
    # Debian's python3-rosidl installs into the system interpreter's dist-packages; a pyenv or
    # venv python3 does not see it. The parser is pure Python, so borrowing it is safe.
    for extra in ("/usr/lib/python3/dist-packages",):
        if os.path.isdir(os.path.join(extra, "rosidl_adapter")) and extra not in sys.path:
            sys.path.append(extra)
    try:
        import rosidl_adapter.parser as parser
        return parser
    except ImportError as e:
        print(f"rosidl_adapter is not importable ({e}); install Debian's python3-rosidl "
              f"(apt-get install python3-rosidl)", file=sys.stderr)
        sys.exit(3)


P = import_rosidl()
SEPARATOR = "=" * 80

PRIMITIVE_SIZES = {
    "bool": 1, "byte": 1, "char": 1, "int8": 1, "uint8": 1,
    "int16": 2, "uint16": 2, "int32": 4, "uint32": 4, "float32": 4,
    "int64": 8, "uint64": 8, "float64": 8,
}
STRUCT_CODES = {
    "bool": "?", "byte": "B", "char": "B", "int8": "b", "uint8": "B", "int16": "h", "uint16": "H",
    "int32": "i", "uint32": "I", "int64": "q", "uint64": "Q", "float32": "f", "float64": "d",
}


def split_definition(text):
    """[(name or None for the root, text)] from a rosbag2 ros2msg definition."""
    parts = []
    name = None
    buf = []
    lines = text.split("\n")
    i = 0
    while i < len(lines):
        line = lines[i]
        if line == SEPARATOR and i + 1 < len(lines) and lines[i + 1].startswith("MSG: "):
            parts.append((name, "\n".join(buf)))
            name = lines[i + 1][len("MSG: "):].strip()
            buf = []
            i += 2
            continue
        buf.append(line)
        i += 1
    parts.append((name, "\n".join(buf)))
    return parts


def short_name(type_name):
    """'pkg/msg/Type' -> ('pkg', 'Type')."""
    bits = type_name.split("/")
    return bits[0], bits[-1]


def field_list(spec):
    return [[f.name, str(f.type)] for f in spec.fields]


class Sampler:
    """Distinct values for every field, and their CDR encoding, from rosidl specs only."""

    def __init__(self, specs):
        self.specs = specs  # "pkg/Type" -> MessageSpecification
        self.counter = 0

    def next(self):
        self.counter += 1
        return self.counter

    def primitive(self, t):
        n = self.next()
        if t == "bool":
            return n % 2 == 1
        if t in ("byte", "char", "uint8"):
            return n % 256
        if t == "int8":
            return -(n % 128)
        if t in ("int16", "int32", "int64"):
            return -n * 7
        if t in ("uint16", "uint32", "uint64"):
            return n * 11
        if t == "float32":
            return n + 0.5
        if t == "float64":
            return n + 0.25
        if t == "string":
            return f"s{n}"
        raise ValueError(f"unsupported primitive {t}")

    def element(self, base):
        if base in PRIMITIVE_SIZES or base == "string":
            return self.primitive(base)
        return self.message(base)

    def message(self, full):
        spec = self.specs.get(full)
        if spec is None:
            raise KeyError(f"no definition for nested type {full}")
        out = {}
        for f in spec.fields:
            t = f.type
            base = t.type if t.is_primitive_type() else f"{t.pkg_name}/{t.type}"
            if t.is_array:
                if t.array_size is not None and not t.is_upper_bound:
                    count = t.array_size
                elif t.array_size is not None:
                    count = min(2, t.array_size)
                else:
                    count = 2
                out[f.name] = [self.element(base) for _ in range(count)]
            else:
                out[f.name] = self.element(base)
        return out


class CdrWriter:
    def __init__(self):
        self.buf = bytearray()

    def align(self, n):
        while len(self.buf) % n:
            self.buf.append(0)

    def prim(self, t, v):
        size = PRIMITIVE_SIZES[t]
        self.align(size)
        self.buf += struct.pack("<" + STRUCT_CODES[t], v)

    def string(self, s):
        data = s.encode("utf-8") + b"\0"
        self.align(4)
        self.buf += struct.pack("<I", len(data))
        self.buf += data

    def element(self, specs, base, v):
        if base in PRIMITIVE_SIZES:
            self.prim(base, v)
        elif base == "string":
            self.string(v)
        else:
            self.message(specs, base, v)

    def message(self, specs, full, value):
        spec = specs[full]
        for f in spec.fields:
            t = f.type
            base = t.type if t.is_primitive_type() else f"{t.pkg_name}/{t.type}"
            v = value[f.name]
            if t.is_array:
                if t.array_size is None or t.is_upper_bound:
                    self.align(4)
                    self.buf += struct.pack("<I", len(v))
                for x in v:
                    self.element(specs, base, x)
            else:
                self.element(specs, base, v)


def check_idl(package_dir):
    try:
        from rosidl_adapter.msg import convert_msg_to_idl
        from rosidl_adapter.srv import convert_srv_to_idl
        from rosidl_parser.definition import IdlLocator
        from rosidl_parser.parser import parse_idl_file
    except ImportError as e:
        return f"skipped: {e} (apt-get install python3-empy for the IDL step)"
    pkg = pathlib.Path(package_dir)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            out = pathlib.Path(tmp)
            devnull = open(os.devnull, "w")
            old, sys.stdout = sys.stdout, devnull
            try:
                for f in sorted((pkg / "msg").glob("*.msg")):
                    convert_msg_to_idl(pkg, "dragline_msgs", f.relative_to(pkg), out / "msg")
                for f in sorted((pkg / "srv").glob("*.srv")):
                    convert_srv_to_idl(pkg, "dragline_msgs", f.relative_to(pkg), out / "srv")
            finally:
                sys.stdout = old
                devnull.close()
            idls = sorted(out.rglob("*.idl"))
            for p in idls:
                parse_idl_file(IdlLocator(out, p.relative_to(out)))
            return f"ok: {len(idls)} IDL files generated and parsed"
    except Exception as e:  # noqa: BLE001 - report whatever rosidl raises
        return f"error: {type(e).__name__}: {e}"


def main():
    with open(sys.argv[1]) as fh:
        req = json.load(fh)
    package_dir = req["package_dir"]
    results = {}
    specs = {}  # "pkg/Type" -> spec, from every definition part and the package files

    # The package's own files, parsed by rosidl: the source of truth for dragline_msgs.
    pkg = pathlib.Path(package_dir)
    file_specs = {}
    file_texts = {}
    for f in sorted((pkg / "msg").glob("*.msg")):
        spec = P.parse_message_file("dragline_msgs", str(f))
        file_specs[f"dragline_msgs/msg/{f.stem}"] = spec
        file_texts[f"dragline_msgs/msg/{f.stem}"] = f.read_text()
        specs[f"dragline_msgs/{f.stem}"] = spec
    for f in sorted((pkg / "srv").glob("*.srv")):
        srv = P.parse_service_file("dragline_msgs", str(f))
        file_specs[f"dragline_msgs/srv/{f.stem}_Request"] = srv.request
        file_specs[f"dragline_msgs/srv/{f.stem}_Response"] = srv.response
        specs[f"dragline_msgs/{f.stem}_Request"] = srv.request
        specs[f"dragline_msgs/{f.stem}_Response"] = srv.response

    roots = {}
    for t in req["types"]:
        name = t["type_name"]
        errors = []
        pkg_name, short = short_name(name)
        root_spec = None
        for part_name, text in split_definition(t["definition"]):
            pname = part_name or name
            ppkg, pshort = short_name(pname)
            # rosbag2 spells a dependency as the field does (pkg/Type), and Foxglove's
            # @foxglove/rosmsg finds a field's type only under that exact name.
            if part_name is not None and part_name.count("/") != 1:
                errors.append(f"dependency header 'MSG: {part_name}' is not of the form pkg/Type")
            try:
                spec = P.parse_message_string(ppkg, pshort, text)
            except Exception as e:  # noqa: BLE001
                errors.append(f"definition part {pname} does not parse: {type(e).__name__}: {e}")
                continue
            specs.setdefault(f"{ppkg}/{pshort}", spec)
            if part_name is None:
                root_spec = spec
        if name in file_specs:
            if name in file_texts and t["msg_text"] != file_texts[name]:
                errors.append("embedded .msg text differs from the package file")
            root_spec = file_specs[name]
        roots[name] = (root_spec, errors, t)

    for name, (root_spec, errors, t) in roots.items():
        entry = {"errors": errors}
        results[name] = entry
        if root_spec is None:
            errors.append("no parsable root definition")
            continue
        rosidl_fields = field_list(root_spec)
        entry["rosidl_fields"] = rosidl_fields
        if rosidl_fields != t["fields"]:
            errors.append(f"fields differ: rosidl {rosidl_fields} vs Rust {t['fields']}")
        # Self-containment: every message type any part mentions must have a part.
        parts = {n for n, _ in split_definition(t["definition"]) if n}
        pkg_name, short = short_name(name)

        def walk(spec, seen):
            for f in spec.fields:
                ft = f.type
                if ft.is_primitive_type():
                    continue
                key = f"{ft.pkg_name}/{ft.type}"
                if key in seen:
                    continue
                seen.add(key)
                if key not in parts:
                    errors.append(f"definition lacks nested type {key}")
                if key in specs:
                    walk(specs[key], seen)
        walk(root_spec, set())
        try:
            key = f"{pkg_name}/{short}"
            specs.setdefault(key, root_spec)
            sample = Sampler(specs).message(key)
            w = CdrWriter()
            w.message(specs, key, sample)
            entry["sample"] = sample
            entry["cdr_hex"] = (bytes([0, 1, 0, 0]) + bytes(w.buf)).hex()
        except Exception as e:  # noqa: BLE001
            errors.append(f"cannot build a sample: {type(e).__name__}: {e}")

    print(json.dumps({
        "parser": P.__file__,
        "idl": check_idl(package_dir),
        "types": results,
    }))


if __name__ == "__main__":
    main()
