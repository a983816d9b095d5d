# How the settle (dynamic relaxation to rest) that produced an equilibrium went.

# True when the system came to rest within the tolerances, with no artificial load acting.
# A state with converged false is not an equilibrium.
bool converged
# Simulated time the settle took, s.
float64 simulated_time
# Integration steps taken.
uint64 steps
# Integration time step, s.
float64 time_step
# Wall-clock time the settle took, s.
float64 wall_time
# Largest particle or body speed at the end, m/s.
float64 max_speed
# Largest body angular rate at the end, rad/s.
float64 max_angular_rate
# Largest net real force on any mass at the end, relative to the rig's total weight (1).
float64 force_residual
# Human-readable outcome: why it stopped, or why it did not converge.
string message
