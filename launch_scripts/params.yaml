# Parameters of the dragline_equilibrium node (`dragline node`), rclcpp params-file layout.
#
# Node keys follow rcl's rule: a key without a leading '/' names a node in the ROOT namespace,
# so `dragline_equilibrium:` would NOT match the node in /dragline. Write the fully qualified
# name (as here) or `/**:` for every node. If you start the node under another name or
# namespace (-r __node:=... / -r __ns:=...), change the key to match, or use `/**:`.
#
# Units: SI (m, s, rad, Hz). Every value below is the built-in default; delete a line to keep
# the default, change it to override. Most can also be changed at run time:
#   ros2 param set /dragline/dragline_equilibrium preset paper
# (rig_file, preset, speeds and settle.* take effect on the next command; initial.*, engine,
# service_mapping and the recording parameters are read-only after startup).
/dragline/dragline_equilibrium:
  ros__parameters:
    # Rig file (YAML, schema dragline-rig/1); empty: the embedded reference rig.
    rig_file: ""
    # Artificial-load preset: paper, project, none; empty: the rig's default (project).
    preset: ""
    # Reel speed of a length command (m/s): the paper's 0.5 ft in 1 s.
    reel_speed: 0.1524
    # Swing speed of an azimuth command (rad/s).
    swing_speed: 0.2
    # ~/transient (and /tf) while settling (Hz); 0 switches it off.
    transient_rate: 20.0
    # Re-send the last equilibrium's /tf this often (Hz); 0: only when it changes.
    tf_rate: 10.0
    settle:
      rest_speed: 1.0e-4          # m/s, every particle and body
      rest_angular_rate: 1.0e-3   # rad/s, every body
      rest_force_residual: 1.0e-6 # largest net force on any mass / rig weight
      rest_hold: 0.1              # s the above must hold with no artificial load
      max_time: 60.0              # s simulated before a settle is reported as not converged
      max_wall: 120.0             # s of wall time before a settle is stopped, not converged
    # Fixed frame of poses, markers and /tf, and the prefix of the body frames.
    world_frame: world
    frame_prefix: ""
    # What the node settles at startup: the paper's manoeuvre start, hoist 26.25 ft and
    # drag 15.1 ft (m, rad).
    initial:
      hoist_length: 8.001
      drag_length: 4.60248
      boom_azimuth: 0.0
    # Settle method: static (the default: the static solve, certified at rest, milliseconds) or
    # dynamic (the paper's damped RK4 settle, seconds per command).
    engine: static
    # ~/settle on the wire: cyclone (rmw_cyclonedds_cpp clients) or enhanced (rmw_fastrtps).
    service_mapping: cyclone
    # A command whose equilibrium puts a rope segment past its rated load: refuse (refused like
    # an unreachable one, naming the segment, its load and its rating) or warn (accepted; the
    # tight-line diagnostics go ERROR).
    over_rating: refuse
    # The tight-line diagnostics go WARN when the smaller margin to a rated load is below this
    # (m of rope reeled in); 0: only the load factor warns.
    tight_line_warn_margin: 0.15
    # Record every message received and published to a rosbag2 bag directory per run, named
    # by its UTC start: <bag_directory>/dragline_<YYYYMMDDTHHMMSSZ>/ holding metadata.yaml and
    # the files dragline_<YYYYMMDDTHHMMSSZ>_<n>.mcap.
    record: true
    bag_directory: ./bags/
    # Roll over to the next file (n + 1) at this size (bytes) / once a file spans this long (s);
    # 0: no limit (rosbag2's max_bag_size and max_bag_duration).
    max_bag_size: 0
    max_bag_duration: 0.0
