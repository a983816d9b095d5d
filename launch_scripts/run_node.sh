#!/bin/sh
# Start the dragline_equilibrium node with the params file, without ROS: the same command line
# `ros2 launch launch_scripts/dragline.launch.py` produces.
#
#   launch_scripts/run_node.sh                        # params.yaml beside this script
#   PARAMS=my.yaml NS=/dragline2 launch_scripts/run_node.sh -p transient_rate:=5.0
#
# Extra arguments are appended inside the --ros-args block (-p, -r, --log-level ...).
# Environment:
#   DRAGLINE_BIN   the executable (default: target/release/dragline of this repository; built
#                  with `cargo build --release` if missing)
#   PARAMS         params file (default: launch_scripts/params.yaml)
#   NS, NODE       namespace and node name (default: /dragline, dragline_equilibrium)
#   ROS_DOMAIN_ID, ROS_AUTOMATIC_DISCOVERY_RANGE, ROS_LOCALHOST_ONLY: as for any ROS 2 node.
# Ctrl-C (SIGINT) or SIGTERM stops the node cleanly within a second.
set -eu

here=$(cd "$(dirname "$0")" && pwd)
repo=$(dirname "$here")
bin=${DRAGLINE_BIN:-$repo/target/release/dragline}
params=${PARAMS:-$here/params.yaml}
ns=${NS:-/dragline}
node=${NODE:-dragline_equilibrium}

if [ ! -x "$bin" ]; then
    if [ -z "${DRAGLINE_BIN:-}" ]; then
        echo "run_node.sh: $bin not found; building it (cargo build --release)" >&2
        (cd "$repo" && cargo build --release)
    else
        echo "run_node.sh: DRAGLINE_BIN=$bin is not an executable" >&2
        exit 2
    fi
fi
if [ ! -r "$params" ]; then
    echo "run_node.sh: cannot read params file $params" >&2
    exit 2
fi

exec "$bin" node --ros-args -r "__node:=$node" -r "__ns:=$ns" --params-file "$params" "$@"
