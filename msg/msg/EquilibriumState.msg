# The rigging's equilibrium for one command (topic `state`, and the Settle service's answer).
# SI units (REP 103): m, N, rad, s. Frame world: origin on the ground on the swing axis, x along
# the boom at azimuth 0, y left, z up.

# stamp: when the equilibrium was computed; frame_id: the world frame (default "world").
std_msgs/Header header

# The command this state answers.
Command command

# Bucket reference point (m) and bucket body-frame orientation, in frame world.
geometry_msgs/Pose bucket_pose
# Bucket centre of mass, m, in frame world.
geometry_msgs/Point bucket_cg

# Bucket attitude relative to the facing frame (boom frame turned to face the excavator), in the
# paper's sequence: pitch about y, then roll about the new x, then yaw about the new z, rad.
# Pitch has the sign of the carry angle.
float64 pitch
float64 roll
float64 yaw
# Angle of the bucket's x axis (rear wall to lip) above the horizontal plane, rad, lip up
# positive: asin(x_bucket . z_world).
float64 carry_angle

# Pose of every body: bucket, spreader_bar, hoist_cluster, drag_cluster.
BodyPose[] bodies
# Tensions of every rope segment, N, with their ratings and rates.
SegmentTension[] segments
# The loads against the rig's ratings and weight (the tight line); `assessed` false when the
# state is not a converged equilibrium.
RigLoad load

# How the settle went; an unconverged report means this is not an equilibrium.
SettleReport report
