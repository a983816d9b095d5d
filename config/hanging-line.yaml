# hanging-line.yaml -- one rope hanging between two fixed points, SI units (m, kg, s, N, rad).
# No bodies: a rig without a bucket is a line between machine points (docs/rig.md, "A line
#   between fixed points"). Nothing is reeled, so `dragline settle` takes no --hoist or --drag:
#   the line's unstretched length is fixed by this file.
# The case the peer comparison runs (benches/peers/hanging_line.py): the reference rig's hoist
#   rope material (EA 89 kN, 0.0675 kg/m, docs/model.md §9) over a 3 m span with a 1 m rise,
#   3.5 m unstretched (the chord is 3.162 m, so the line sags), 20 beads. Its analytic answer is
#   Irvine's elastic catenary (src/catenary.rs; tests/engine_hanging_line.rs compares the two).
schema: dragline-rig/1
name: a hanging line between two fixed points (3.5 m, EA 89 kN, 20 beads)
units: {length: m, mass: kg, time: s, force: N, angle: rad}
gravity: 9.80665            # m/s^2, acts along -z

# The two ends, fixed in the world frame (m; at boom azimuth 0, which turns them about z).
machine:
  end_a: [0.0, 0.0, 0.0]    # m, the line's `from` end
  end_b: [3.0, 0.0, 1.0]    # m, the line's `to` end: 3 m along x, 1 m higher

ropes:
  line:
    from: machine.end_a
    to: machine.end_b
    particles: 20            # beads; 21 equal elements of 3.5/21 m
    mass_per_length: 0.0675  # kg/m
    length: 3.5              # m, unstretched
    ea_static: 89000.0       # N; at rest the tension is EA * strain
    ea_dynamic_arm: 89000.0  # N; = ea_static, as the reference rig's ropes (shapes the transient only)
    relaxation_time: 0.01    # s, as the reference rig's ropes (transient only)

# Rest criterion (docs/model.md §7). The force residual is relative to the line's weight
# (2.32 N), so 1e-8 of it is 2.3e-8 N on any bead: far below the 20-bead model's own difference
# from the continuous catenary, which is what a comparison with it should see.
settle:
  rest_speed: 1.0e-6              # m/s, every bead
  rest_force_residual: 1.0e-8     # largest net real force on any bead / line weight
  rest_hold: 0.1                  # s the above must hold with f_T = 0
  max_time: 60.0                  # s of simulated time before a settle is declared not converged
  time_step_safety: 0.8           # RK4 step / its stability bound, as the reference rig

# Artificial loads (docs/model.md §6): mass-proportional linear damping on every bead, so the
# dynamic settle comes to rest; they vanish at rest and do not move the equilibrium.
default_artificial_loads: linear
artificial_loads_linear:
  default: {damping_rate: 6.0}    # 1/s
  time_factor: {ramp_up: 0.05, ramp_down: 0.05, while_moving: 1.0}   # s, s, fraction (f_T while moving)
