"""ROS 2 launch file: the dragline_equilibrium node with a params file.

    ros2 launch launch_scripts/dragline.launch.py
    ros2 launch launch_scripts/dragline.launch.py params_file:=/path/to/my_params.yaml \
        namespace:=/dragline node_name:=dragline_equilibrium \
        binary:=/path/to/target/release/dragline

The node is a plain executable (no ROS installation needed to build or run it), so the launch
file names it by path; launch_ros appends `--ros-args -r __node:=... -r __ns:=...
--params-file ...`, which the node parses as rclcpp does. Keys in the params file must match
the node's fully qualified name (`/dragline/dragline_equilibrium:`) or be `/**:`; with other
names or namespaces, adjust them (see params.yaml).

ROS_DOMAIN_ID, ROS_AUTOMATIC_DISCOVERY_RANGE and ROS_LOCALHOST_ONLY are inherited from the
environment and honoured as rclcpp honours them.
"""

import os

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)


def generate_launch_description():
    binary = LaunchConfiguration("binary")
    params_file = LaunchConfiguration("params_file")
    namespace = LaunchConfiguration("namespace")
    node_name = LaunchConfiguration("node_name")
    log_level = LaunchConfiguration("log_level")
    return LaunchDescription([
        DeclareLaunchArgument(
            "binary",
            default_value=os.environ.get(
                "DRAGLINE_BIN", os.path.join(REPO, "target", "release", "dragline")),
            description="the dragline executable (cargo build --release)"),
        DeclareLaunchArgument(
            "params_file", default_value=os.path.join(HERE, "params.yaml"),
            description="rclcpp-style parameters file"),
        DeclareLaunchArgument("namespace", default_value="/dragline"),
        DeclareLaunchArgument("node_name", default_value="dragline_equilibrium"),
        DeclareLaunchArgument("log_level", default_value="info"),
        Node(
            executable=binary,
            arguments=["node"],
            name=node_name,
            namespace=namespace,
            parameters=[params_file],
            ros_arguments=["--log-level", log_level],
            output="screen",
            # SIGINT on Ctrl-C; the node exits cleanly within a second.
            sigterm_timeout="5",
        ),
    ])
