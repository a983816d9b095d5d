# The payload estimated from a pair of measured rope tensions (latched topic
# `payload_estimate`): the mass (and, where the data determine it, its CG along the bucket)
# whose equilibrium at the node's current command puts the measured tensions at the rig's
# measuring points (`measurements:` in the rig file). Weighted least squares, 1 sigma from the
# normal matrix. Only converged estimates are published. SI units: kg, m, N.

# stamp: when the later of the two measurements arrived (its sender's source timestamp if it
# had one); frame_id is not used.
std_msgs/Header header

# The command (the node's accepted equilibrium) the estimate was made at; its stamp is the
# command's.
Command command

# The measured tensions, N, and the 1 sigma each was weighed with, N.
float64 hoist_tension_measured
float64 drag_tension_measured
float64 hoist_sigma
float64 drag_sigma
# The model's tensions at the measuring points at the estimate, N.
float64 hoist_tension_predicted
float64 drag_tension_predicted

# Payload mass and its 1 sigma, kg.
float64 mass
float64 mass_sigma
# True when the CG along the bucket's body x was estimated too; when false the rig's payload
# CG was assumed and cg_x, cg_x_sigma are NaN.
bool cg_estimated
# Payload CG along the bucket's body x and its 1 sigma, m.
float64 cg_x
float64 cg_x_sigma
# sqrt(sum (T_model - T_measured)^2), N.
float64 residual
# True when the fit settled within its iterations (always true here: unconverged estimates are
# not published).
bool converged
# True when the mass was held at 0: the tensions are lighter than an empty bucket's.
bool at_zero
# Gauss-Newton iterations.
uint32 iterations
