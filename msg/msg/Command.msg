# A command for all three machine motions at once (topic `command`).
# SI units (REP 103). Lengths are measured from the drum, as the machine pays rope out: they
# include the rope still inside the machine (the rig's reel offset).

# stamp: when the command was issued; frame_id is not used.
std_msgs/Header header

# Hoist rope payout, m.
float64 hoist_length
# Drag rope payout, m.
float64 drag_length
# Boom azimuth about the world z axis, rad (0: boom along +x, positive counter-clockwise seen
# from above).
float64 boom_azimuth
