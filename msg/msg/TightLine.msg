# The tight line at the node's equilibrium (latched topic `~/tight_line`): the loads against the
# rig's ratings and weight, and how far each rope can be reeled in before a rating is reached.
# Published after every converged, accepted equilibrium, once its margins are computed (a few
# ms after `state`). SI units: m, N, N/m.

# stamp: when the margins were computed; frame_id: the world frame (default "world").
std_msgs/Header header

# The command of the equilibrium (its stamp: the command's).
Command command

# The loads (as in `state.load`).
RigLoad load

# Margins along the drag and the hoist rope.
RatingMargin drag_margin
RatingMargin hoist_margin
