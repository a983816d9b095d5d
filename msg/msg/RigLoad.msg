# The loads of one equilibrium against the rig's ratings and weight (the tight line), SI units.
# Part of `state` and of `~/tight_line`.

# True when the equilibrium was assessed: converged, and its Jacobian regular. When false
# (a transient, an unconverged state) every number below is NaN and every string empty.
bool assessed
# Weight the model carries, payload included, N.
float64 weight
# The most loaded segment and its largest element tension, N.
string largest_segment
float64 largest_load
# largest_load / weight (1): about 1 when the rig hangs, tens when hoist and drag pull against
# each other.
float64 load_factor
# The rig's threshold for tight_line (`limits.tight_line_load_factor`, 1).
float64 tight_line_load_factor
# True when load_factor >= tight_line_load_factor.
bool tight_line
# d largest_load / d commanded hoist and drag length, N/m.
float64 largest_rate_hoist
float64 largest_rate_drag
# The rated segment nearest its rating: its name, load (N), rated load (N) and load / rating
# (1). Empty and NaN when no segment of the rig is rated. A ratio above 1 is past the rating.
string highest_ratio_segment
float64 highest_ratio_load
float64 highest_ratio_rated_load
float64 highest_ratio
