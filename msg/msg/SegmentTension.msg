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
# The segment's rated load from the rig file (`rated_load`), N; NaN when the rig gives none.
float64 rated_load
# tension_max / rated_load (1); above 1 the segment is past its rating. NaN when unrated.
float64 load_ratio
# d tension_max / d commanded hoist length, N/m, from the equilibrium's own Jacobian: reeling
# the hoist rope in by 1 m changes tension_max by about minus this. NaN when the state was not
# assessed (a transient, an unconverged state; see RigLoad.assessed).
float64 rate_hoist
# d tension_max / d commanded drag length, N/m. NaN when not assessed.
float64 rate_drag
