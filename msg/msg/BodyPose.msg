# Pose of one rigid body of the rigging.

# Body name: bucket, spreader_bar, hoist_cluster, drag_cluster.
string name
# The body's reference point (m) and the orientation of its body frame (unit quaternion), in
# frame world. Body frame: x toward the excavator, y left, z up when the body sits level.
geometry_msgs/Pose pose
