#!/bin/sh
# The paper's manoeuvre, sent to a running node with the ROS 2 command line tools (run it on a
# machine with ROS 2 sourced, on the node's ROS_DOMAIN_ID):
#
#   hoist 26.25 ft (8.001 m) held; drag 15.1, 14.6, 14.1, 13.6, 13.1 ft
#   (4.60248, 4.45008, 4.29768, 4.14528, 3.99288 m), each move then a 10 s hold.
#
# The node reels at its reel_speed parameter (0.1524 m/s: a 0.5 ft move takes 1 s) and
# publishes the converged equilibrium on the latched topics; this script prints the carry
# angle after each hold. Watch it live in another terminal:
#   ros2 topic echo /dragline/carry_angle
#   ros2 topic echo /dragline/dragline_equilibrium/transient --field carry_angle
#
#   launch_scripts/paper_manoeuvre.sh            # namespace /dragline
#   NS=/other HOLD=5 launch_scripts/paper_manoeuvre.sh
set -eu

ns=${NS:-/dragline}
hold=${HOLD:-10}

if ! command -v ros2 >/dev/null 2>&1; then
    echo "paper_manoeuvre.sh: 'ros2' not found; source your ROS 2 installation first" >&2
    exit 2
fi

echo "hoist 26.25 ft = 8.001 m"
ros2 topic pub --once -w 1 "$ns/hoist_length_cmd" std_msgs/msg/Float64 "{data: 8.001}"
sleep 1

for pair in "15.1 4.60248" "14.6 4.45008" "14.1 4.29768" "13.6 4.14528" "13.1 3.99288"; do
    set -- $pair
    echo "drag $1 ft = $2 m"
    ros2 topic pub --once -w 1 "$ns/drag_length_cmd" std_msgs/msg/Float64 "{data: $2}"
    # 1 s of reeling, then the hold.
    sleep $((1 + hold))
    echo "  carry angle (rad):"
    ros2 topic echo --once "$ns/carry_angle" std_msgs/msg/Float64 | sed 's/^/    /'
done
echo "full state: ros2 topic echo --once $ns/state"
