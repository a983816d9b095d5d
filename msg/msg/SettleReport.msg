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
# How the equilibrium was found: "static" (solved directly, then certified at rest) or
# "dynamic" (the damped RK4 settle, at rest when its rest check held).
string method
# Iterations of the static solve; 0 for the dynamic settle.
uint32 static_iterations
# The rest certificate of the answer (of the static solve, or made when the dynamic settle's
# rest hold completed): true when the tangent stiffness reduced to the free degrees of freedom
# passed the Cholesky test (the equilibrium is stable). False when it failed, or when no
# certificate was made.
bool stiffness_positive_definite
# Smallest omega^2 of K x = omega^2 M x at the answer (an upper-bound estimate), 1/s^2; the
# slowest mode's period is 2 pi / sqrt of it. NaN when stiffness_positive_definite is false.
float64 smallest_omega_squared
# Human-readable outcome: why it stopped, or why it did not converge.
string message
