#!/usr/bin/env python3
"""Regenerate the malformed-rig corpus beside this script from config/reference-rig.yaml.

Each file is a small edit of the reference rig (or, for the few that are not rig files at all,
a few hand-written lines) with a first line `# BAD: <what is wrong>`. tests/rig_errors.rs holds
the table of what each one must produce; tests/cli_errors.rs feeds them to the binary.

Run from anywhere: `python3 tests/data/bad-rigs/make_corpus.py [REFERENCE_RIG]` (default: the
repository's config/reference-rig.yaml; pass another copy, e.g. the committed one from
`git show HEAD:config/reference-rig.yaml`, to keep a colleague's uncommitted edits out of the
corpus). Every edit checks that the text
it replaces occurs exactly once in the section it names, so a change to the reference rig that
invalidates an edit fails loudly here instead of silently producing a good rig.
"""

import pathlib
import re
import sys

HERE = pathlib.Path(__file__).resolve().parent
REF_PATH = sys.argv[1] if len(sys.argv) > 1 else HERE / "../../../config/reference-rig.yaml"
REF = pathlib.Path(REF_PATH).resolve().read_text()


def lines(text):
    return text.split("\n")


def section(ls, path):
    """Line range [start, end) of the block under a dotted path of mapping keys (2-space indent)."""
    start, end, indent = 0, len(ls), -2
    for key in path.split("."):
        indent += 2
        head = " " * indent + key + ":"
        hits = [i for i in range(start, end) if ls[i].startswith(head)]
        assert len(hits) == 1, f"{path}: `{head}` found {len(hits)} times"
        start = hits[0]
        end = start + 1
        while end < len(ls) and (
            ls[end].strip() == "" or ls[end].startswith(" " * (indent + 1))
        ):
            end += 1
    return start, end


def sub(text, path, old, new):
    """Replace `old` (occurring once in the block under `path`; "" = whole file) by `new`."""
    ls = lines(text)
    start, end = (0, len(ls)) if path == "" else section(ls, path)
    hits = [i for i in range(start, end) if old in ls[i]]
    assert len(hits) == 1, f"{path}: `{old}` found {len(hits)} times"
    i = hits[0]
    if new is None:
        del ls[i]
    else:
        ls[i] = ls[i].replace(old, new)
    return "\n".join(ls)


def setval(text, path, key, value):
    """Set the scalar of `key:` (once in the block under `path`) to `value`, whatever it was."""
    ls = lines(text)
    start, end = section(ls, path)
    pat = re.compile(r"^(\s*" + re.escape(key) + r":\s*)([^#\s]+)")
    hits = [i for i in range(start, end) if pat.match(ls[i])]
    assert len(hits) == 1, f"{path}: `{key}:` found {len(hits)} times"
    ls[hits[0]] = pat.sub(lambda m: m.group(1) + value, ls[hits[0]], count=1)
    return "\n".join(ls)


def delete(text, path, old):
    return sub(text, path, old, None)


def delete_block(text, path):
    ls = lines(text)
    start, end = section(ls, path)
    del ls[start:end]
    return "\n".join(ls)


def insert_after(text, path, old, block):
    ls = lines(text)
    start, end = (0, len(ls)) if path == "" else section(ls, path)
    hits = [i for i in range(start, end) if old in ls[i]]
    assert len(hits) == 1, f"{path}: `{old}` found {len(hits)} times"
    ls[hits[0] + 1 : hits[0] + 1] = block.split("\n")
    return "\n".join(ls)


R = REF
CORPUS = {}


def bad(name, why, text):
    assert name not in CORPUS, name
    CORPUS[name] = (why, text)


# --- not a rig file at all ------------------------------------------------------------------
bad("not-yaml", "not YAML at all (an INI-style file with an unclosed quote)",
    '[rig]\nname = "seed paper\nmass = 5.497523\n\tbroken: [1, 2\n')
bad("not-mapping", "YAML, but a list rather than a mapping",
    "- schema: dragline-rig/1\n- gravity: 9.80665\n")
bad("scalar-document", "YAML, but a single string rather than a mapping",
    "dragline rig, see reference-rig.yaml\n")
bad("empty", "an empty document: nothing but this comment", "")
bad("multi-document", "two YAML documents in one file",
    R + "\n---\nschema: dragline-rig/1\n")
bad("duplicate-key", "`gravity` given twice",
    insert_after(R, "", "gravity: 9.80665", "gravity: 9.81"))
bad("alias-bomb", "a YAML alias bomb (billion laughs): the parser must refuse it, not expand it",
    "a: &a [x, x, x, x, x, x, x, x, x, x]\n"
    + "".join(
        f"{c}: &{c} [{', '.join(['*' + p] * 10)}]\n"
        for p, c in zip("abcdefghij", "bcdefghijk")
    ))
bad("deep-nesting", "10,000 nested lists: the parser must refuse it, not overflow its stack",
    "schema: " + "[" * 10000 + "]" * 10000 + "\n")
# binary-garbage.yaml is written below (bytes, not text).

# --- schema and units -----------------------------------------------------------------------
bad("schema-missing", "no `schema` key", delete(R, "", "schema: dragline-rig/1"))
bad("schema-wrong", "`schema` is a version this program does not read",
    sub(R, "", "schema: dragline-rig/1", "schema: dragline-rig/2"))
bad("schema-not-string", "`schema` is a number",
    sub(R, "", "schema: dragline-rig/1", "schema: 1"))
bad("units-length-ft", "`units.length` is ft (the file must be SI)",
    sub(R, "", "{length: m,", "{length: ft,"))
bad("units-force-lbf", "`units.force` is lbf (the file must be SI)",
    sub(R, "", "force: N,", "force: lbf,"))
bad("units-missing-angle", "`units` has no `angle`",
    sub(R, "", ", angle: rad}", "}"))

# --- missing keys, one per section ----------------------------------------------------------
bad("gravity-missing", "no `gravity`", delete(R, "", "gravity: 9.80665"))
bad("boom-point-missing", "no `machine.boom_point`", delete(R, "machine", "boom_point:"))
bad("hoist-reel-offset-missing", "no `machine.hoist_reel_offset`",
    delete(R, "machine", "hoist_reel_offset:"))
bad("bucket-mass-missing", "no `bodies.bucket.mass`", delete(R, "bodies.bucket", "mass:"))
bad("spreader-inertia-missing", "no `bodies.spreader_bar.inertia`",
    delete(R, "bodies.spreader_bar", "inertia:"))
bad("rope-from-missing", "no `ropes.hoist_rope.from`", delete(R, "ropes.hoist_rope", "from:"))
bad("rope-particles-missing", "no `ropes.drag_chain_left.particles`",
    delete(R, "ropes.drag_chain_left", "particles:"))
bad("rope-ea-static-missing", "no `ropes.dump_rope.ea_static`",
    delete(R, "ropes.dump_rope", "ea_static:"))
bad("limits-hoist-missing", "no `limits.hoist_length`", delete(R, "limits", "hoist_length:"))
bad("bucket-missing", "no body named `bucket` (the drag chains and lower hoist chains renamed "
    "to a `pan`)",
    sub(sub(sub(sub(sub(sub(sub(R, "bodies", "  bucket:", "  pan:"),
        "ropes.lower_hoist_chain_left", "bucket.", "pan."),
        "ropes.lower_hoist_chain_right", "bucket.", "pan."),
        "ropes.drag_chain_left", "bucket.", "pan."),
        "ropes.drag_chain_right", "bucket.", "pan."),
        "ropes.dump_rope", "to: bucket.", "to: pan."),
        "artificial_loads_paper", "  bucket:", "  pan:"))

# --- wrong values ---------------------------------------------------------------------------
bad("mass-negative", "the bucket's mass is negative",
    sub(R, "bodies.bucket", "mass: 5.497523", "mass: -5.497523"))
bad("mass-zero", "the drag cluster's mass is zero",
    sub(R, "bodies.drag_cluster", "mass: 0.09092", "mass: 0"))
bad("gravity-negative", "`gravity` is negative (it is a magnitude; it acts along -z)",
    sub(R, "", "gravity: 9.80665", "gravity: -9.80665"))
bad("inertia-zero", "a principal moment of the hoist cluster is zero",
    sub(R, "bodies.hoist_cluster", "inertia: [0.000065079,", "inertia: [0.0,"))
bad("inertia-negative", "a principal moment of the drag cluster is negative",
    sub(R, "bodies.drag_cluster", "0.000029828,", "-0.000029828,"))
bad("inertia-not-positive-definite", "a full inertia tensor (6 entries) that is not positive "
    "definite: Ixy^2 > Ixx*Iyy",
    sub(R, "bodies.bucket", "inertia: [0.071234672, 0.085863948, 0.011944756]",
        "inertia: [0.071234672, 0.085863948, 0.011944756, 0.09, 0.0, 0.0]"))
bad("inertia-four-entries", "an inertia with 4 entries (3 or 6 are accepted)",
    sub(R, "bodies.spreader_bar", "0.004596223]", "0.004596223, 0.0]"))
bad("gravity-not-number", "`gravity` is text",
    sub(R, "", "gravity: 9.80665", "gravity: standard"))
bad("vector-element-not-number", "an element of the bucket's cg is text",
    sub(R, "bodies.bucket", "cg: [0.093208, 0.0,", "cg: [0.093208, zero,"))
bad("vector-two-elements", "`machine.boom_point` has 2 numbers, 3 needed",
    sub(R, "machine", "boom_point: [5.73024, 0.0, 3.38328]", "boom_point: [5.73024, 3.38328]"))
bad("point-not-list", "a body point is a single number",
    sub(R, "bodies.bucket.points", "arch: [0.21336, 0.0, 0.109728]", "arch: 0.21336"))
bad("nan-cg", "the bucket's cg z is .nan",
    sub(R, "bodies.bucket", "0.0, -0.020726]", "0.0, .nan]"))
bad("inf-ea-static", "the hoist rope's ea_static is .inf",
    sub(R, "ropes.hoist_rope", "ea_static: 88964.432", "ea_static: .inf"))
bad("minus-inf-limit", "the drag length limit's minimum is -.inf",
    sub(R, "limits", "drag_length: [1.2, 6.1]", "drag_length: [-.inf, 6.1]"))
bad("tagged-mass", "the bucket's mass carries a YAML tag `!slug` (a unit the program ignores)",
    sub(R, "bodies.bucket", "mass: 5.497523", "mass: !slug 0.3767"))
bad("key-not-string", "a top-level key that is a list, not a string",
    insert_after(R, "", "gravity: 9.80665", "? [extra, key]\n: 1"))
bad("control-char-in-string", "an anchor holds a line break (a message quoting it would not "
    "be one line)",
    sub(R, "ropes.lower_hoist_chain_left", "to: bucket.trunnion_left",
        'to: "bucket.trunnion_left\\nerror: forged second line"'))
bad("control-char-in-key", "a rope's name holds an escape character",
    sub(R, "ropes", "  drag_rope:", '  "drag_rope\\e[31m":'))

# --- references -----------------------------------------------------------------------------
bad("unknown-body", "a drag chain is attached to a body that does not exist (typo)",
    sub(R, "ropes.drag_chain_left", "to: drag_cluster.", "to: drag_clutser."))
bad("unknown-body-point", "a lower hoist chain is attached to a point the bucket does not have",
    sub(R, "ropes.lower_hoist_chain_right", "to: bucket.trunnion_right",
        "to: bucket.trunion_right"))
bad("unknown-machine-point", "the drag rope ends at a machine point that does not exist",
    sub(R, "ropes.drag_rope", "to: machine.fairlead", "to: machine.fairleed"))
bad("anchor-without-owner", "`from` names a point without its owner (not owner.point)",
    sub(R, "ropes.hoist_rope", "from: machine.boom_point", "from: boom_point"))
bad("rope-to-itself", "a chain runs from a point to the same point",
    sub(R, "ropes.upper_hoist_chain_left", "to: spreader_bar.upper_left",
        "to: hoist_cluster.upper_chain_left"))
bad("sheave-on-machine", "the dump rope's sheave is a machine point (a sheave sits on a body)",
    sub(R, "ropes.dump_rope", "via: hoist_cluster.dump_sheave", "via: machine.boom_point"))
bad("sheave-at-rope-end", "the dump rope's sheave is the point its `from` end is attached to",
    sub(R, "ropes.dump_rope", "via: hoist_cluster.dump_sheave", "via: drag_cluster.dump_rope"))

# --- ropes ----------------------------------------------------------------------------------
bad("particles-zero", "the drag rope has 0 particles",
    sub(R, "ropes.drag_rope", "particles: 6", "particles: 0"))
bad("particles-fraction", "a chain has 2.5 particles",
    sub(R, "ropes.lower_hoist_chain_left", "particles: 2", "particles: 2.5"))
bad("particles-huge", "the hoist rope has 4 billion particles (the model would need ~190 GB)",
    sub(R, "ropes.hoist_rope", "particles: 10", "particles: 4000000000"))
bad("particles-split-sum", "the dump rope's particles_split adds up to 6, particles is 5",
    sub(R, "ropes.dump_rope", "particles_split: [3, 2]", "particles_split: [3, 3]"))
bad("particles-split-huge", "the dump rope's particles_split has a 1e300 side (overflows a count)",
    sub(R, "ropes.dump_rope", "particles_split: [3, 2]", "particles_split: [1.0e300, 1.0e300]"))
bad("particles-split-missing", "the dump rope runs over a sheave but has no particles_split",
    delete(R, "ropes.dump_rope", "particles_split:"))
bad("length-negative", "a chain's length is negative",
    sub(R, "ropes.drag_chain_right", "length: 0.59055", "length: -0.59055"))
bad("reel-unknown", "a rope reeled on a drum that does not exist",
    sub(R, "ropes.hoist_rope", "{reeled: hoist}", "{reeled: swing}"))
bad("two-hoist-reels", "two ropes reeled on the hoist drum (and none on the drag drum)",
    sub(R, "ropes.drag_rope", "{reeled: drag}", "{reeled: hoist}"))
bad("no-drag-reel", "no rope is reeled on the drag drum",
    sub(R, "ropes.drag_rope", "length: {reeled: drag}", "length: 4.0"))
bad("reeled-over-sheave", "the dump rope (which runs over a sheave) is reeled",
    sub(R, "ropes.dump_rope", "length: 1.088136", "length: {reeled: drag}"))
bad("free-body", "a body (a counterweight) that no rope is attached to",
    insert_after(R, "bodies.drag_cluster.points", "dump_rope:",
                 "  counterweight:\n"
                 "    mass: 1.0\n"
                 "    cg: [0.0, 0.0, 0.0]\n"
                 "    inertia: [0.01, 0.01, 0.01]\n"
                 "    points:\n"
                 "      hook: [0.0, 0.0, 0.1]"))
bad("free-group", "the four bodies hang from each other but not from the machine: the hoist "
    "rope runs boom point to fairlead, the drag rope drag cluster to hoist cluster",
    sub(sub(R, "ropes.hoist_rope", "to: hoist_cluster.hoist_socket", "to: machine.fairlead"),
        "ropes.drag_rope", "to: machine.fairlead", "to: hoist_cluster.hoist_socket"))

# --- artificial loads -----------------------------------------------------------------------
bad("preset-unknown-member", "the paper preset has an entry `dump_ropes` (no such rope or body)",
    sub(R, "artificial_loads_paper", "  dump_rope:", "  dump_ropes:"))
bad("preset-missing-member", "the paper preset has no entry for the spreader bar and no default",
    delete_block(R, "artificial_loads_paper.spreader_bar"))
bad("preset-min-above-max", "the paper preset's bucket min_force exceeds its max_force",
    sub(R, "artificial_loads_paper.bucket", "min_force: 0.167698", "min_force: 2000.0"))
bad("preset-negative-factor", "the paper preset's hoist rope force_factor is negative",
    sub(R, "artificial_loads_paper.hoist_rope", "force_factor: 12.7361489",
        "force_factor: -12.7361489"))
bad("preset-while-moving", "the project preset's time_factor.while_moving is above 1",
    sub(R, "artificial_loads_project", "while_moving: 1.0}", "while_moving: 1.5}"))
bad("default-preset-unknown", "`default_artificial_loads` names a preset that does not exist",
    sub(R, "", "default_artificial_loads: project", "default_artificial_loads: fast"))
bad("no-preset", "no artificial_loads_<name> preset at all",
    delete(delete_block(delete_block(R, "artificial_loads_paper"), "artificial_loads_project"),
           "", "default_artificial_loads: project"))

# --- limits, settle, payload ----------------------------------------------------------------
bad("limits-min-above-max", "`limits.drag_length` is [max, min]",
    sub(R, "limits", "drag_length: [1.2, 6.1]", "drag_length: [6.1, 1.2]"))
bad("limits-min-equals-max", "`limits.boom_azimuth` is an empty range [0, 0]",
    sub(R, "limits", "boom_azimuth: [-3.14159265, 3.14159265]", "boom_azimuth: [0.0, 0.0]"))
bad("hoist-limit-below-offset", "the hoist minimum is shorter than the hoist reel offset "
    "(no free rope)",
    sub(R, "limits", "hoist_length: [7.2, 10.4]", "hoist_length: [6.5, 10.4]"))
bad("time-step-safety", "`settle.time_step_safety` is above 1 (beyond the RK4 stability limit)",
    setval(R, "settle", "time_step_safety", "1.5"))
bad("reel-speed-subnormal", "`settle.reel_speed` is 5e-324 m/s (positive, but a reel of centuries)",
    setval(R, "settle", "reel_speed", "5e-324"))
bad("rest-speed-huge", "`settle.rest_speed` is 1e308 m/s (would call a moving rig at rest)",
    setval(R, "settle", "rest_speed", "1e308"))
bad("payload-above-max", "the payload is heavier than limits.max_payload",
    sub(R, "", "payload: {mass: 0.0,", "payload: {mass: 25.0,"))

for old in HERE.glob("*.yaml"):
    old.unlink()
for name, (why, text) in CORPUS.items():
    body = text if text.endswith("\n") or text == "" else text + "\n"
    (HERE / f"{name}.yaml").write_text(f"# BAD: {why}\n{body}")

# Binary garbage: a comment line, then bytes that are not UTF-8 (and NULs, and control bytes).
garbage = bytes((i * 167 + 13) % 256 for i in range(512))
(HERE / "binary-garbage.yaml").write_bytes(
    b"# BAD: binary garbage (not UTF-8 text)\n" + b"\x89PNG\r\n\x1a\n\x00\xff\xfe" + garbage
)
print(f"wrote {len(CORPUS) + 1} files to {HERE}")
