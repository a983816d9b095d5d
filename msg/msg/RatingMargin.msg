# How far one rope can be reeled in from the command before some segment reaches its rated
# load (by continuation of static solves along the commanded length), m.

# Which rope: "hoist" or "drag".
string reel
# How the search ended:
#   "rating"      a segment reaches its rating `margin` in from the command;
#   "over_now"    already past a rating at the command (margin 0);
#   "limit"       the rope's length limit comes first: no rating is reached within it;
#   "unreachable" reeling in reaches a state the rig cannot take first (see reason);
#   "not_solved"  a static solve failed on the way (see reason);
#   "unrated"     no segment is rated, or the rig does not reel this rope.
string end
# Commanded length the search started from and where it ended (the rating's crossing, the
# limit, or the last state reached), m.
float64 from_length
float64 to_length
# from_length - to_length, m: how far the rope can be reeled in.
float64 margin
# The segment that reaches its rating ("rating", "over_now"); empty otherwise.
string segment
# Why the search stopped short ("unreachable", "not_solved", "unrated"); empty otherwise.
string reason
# Static solves taken.
uint32 solves
