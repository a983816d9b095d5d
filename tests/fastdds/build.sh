#!/usr/bin/env bash
# Builds the Fast DDS 2.x C++ peer (tests/fastdds/peer.cpp) that tests/node_interop.rs runs
# against the node: fastddsgen turns tests/fastdds/idl/*.idl (the ROS 2 types as rosidl's DDS
# IDL) into C++ under target/fastdds/gen (never into the source tree), and g++ compiles them with
# the peer into target/fastdds/fastdds_peer, linked against Debian's libfastrtps and libfastcdr
# (packages fastddsgen, libfastrtps-dev, libfastcdr-dev, g++). Called by .ci/run after the cargo
# build. Idempotent: does nothing when the binary is newer than every source here.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
cd "$here/../.."
out="${CARGO_TARGET_DIR:-target}/fastdds"
bin="$out/fastdds_peer"
sources=("$here"/idl/*.idl "$here/peer.cpp" "$here/build.sh")

if [ -x "$bin" ]; then
    newer=$(find "${sources[@]}" -newer "$bin" | head -n 1)
    if [ -z "$newer" ]; then
        echo "fastdds peer up to date: $bin"
        exit 0
    fi
fi
for tool in fastddsgen g++; do
    command -v "$tool" >/dev/null 2>&1 || { echo "build.sh: $tool not found (apt-get install fastddsgen libfastrtps-dev libfastcdr-dev g++)" >&2; exit 1; }
done

rm -rf "$out/gen"
mkdir -p "$out/gen"
fastddsgen -replace -d "$out/gen" -I "$here/idl" "$here"/idl/*.idl >"$out/fastddsgen.log" 2>&1 \
    || { cat "$out/fastddsgen.log" >&2; exit 1; }
g++ -std=c++17 -O1 -Wall -I "$out/gen" "$out"/gen/*.cxx "$here/peer.cpp" \
    -lfastrtps -lfastcdr -o "$bin.tmp"
mv "$bin.tmp" "$bin"
echo "built $bin"
