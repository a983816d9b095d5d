# Tensions along one rope segment at equilibrium, N.

# Segment name: hoist_rope, drag_rope, dump_rope, left_drag_chain, right_drag_chain,
# left_upper_hoist_chain, right_upper_hoist_chain, left_lower_hoist_chain, right_lower_hoist_chain.
string name
# Tension of the segment's first element, at its "from" end (see the rig's topology), N.
float64 tension_start
# Tension of the segment's last element, at its "to" end, N.
float64 tension_end
# Largest element tension along the segment, N.
float64 tension_max
# True when the segment no longer carries load: an element is slack, or a chain sags (its
# lowest tension is below its own weight).
bool slack
