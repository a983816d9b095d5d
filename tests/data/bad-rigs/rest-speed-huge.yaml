# BAD: `settle.rest_speed` is 1e308 m/s (would call a moving rig at rest)
# reference-rig.yaml -- the seed paper's 1/16-scale dragline rig, SI units (m, kg, s, N, rad).
# Conversions: 1 ft = 0.3048 m, 1 slug = 14.593903 kg, 1 lbf = 4.4482216 N,
#   1 slug*ft^2 = 1.3558179 kg*m^2, 1 slug/ft = 47.880259 kg/m, 1 ft*lbf = 1.3558180 N*m.
# Sources: [T1] Table 1, [T2] Table 2, [T3] Table 3, [P] paper text, [R] reference choice (plausible
#   value; the paper does not give it), [G] geometry chosen so that the paper's example manoeuvre
#   (hoist 26.25 ft, drag 15.1..13.1 ft) gives carry angles close to the paper's.
# The paper never printed its rigging geometry: every [R] and [G] value is a plausible guess.
# At the longest example drags (15.1, 14.6 ft) the drag chains carry less than their own weight:
# the dump rope takes most of the drag pull there. Short drag at short hoist tight-lines.
schema: dragline-rig/1
name: seed-paper 1/16-scale dragline (Tables 1-3)
units: {length: m, mass: kg, time: s, force: N, angle: rad}
gravity: 9.80665            # m/s^2, acts along -z

# What the rig can reach (commanded lengths, m, measured from the drum; azimuth rad).  Commands
# outside are refused before any settle.  Maxima are the drum capacities [R].
limits:
  hoist_length: [7.2, 10.4]       # m; free length 0.34 .. 3.54 m (offset 6.858 m)
  drag_length: [1.2, 6.1]         # m; free length 0.96 .. 5.86 m (offset 0.244 m)
  boom_azimuth: [-3.14159265, 3.14159265]   # rad
  ground_z: 0.0                   # m; no bucket point may settle below the ground
  min_hoist_tension_fraction: 0.01  # hoist largest tension below 1 % of the rig weight = slack hoist
  max_payload: 20.0               # kg (a full 1/16-scale bucket of wet sand is about 8 kg) [R]

# Settle criterion (docs/model.md section 7) and manoeuvre speeds.
settle:
  rest_speed: 1e308               # m/s, every particle and body
  rest_angular_rate: 1.0e-3       # rad/s, every body
  rest_force_residual: 1.0e-6     # largest net real force on any mass / rig weight
  rest_hold: 0.1                 # s the above must hold with f_T = 0
  max_time: 60.0                  # s of simulated time before a settle is declared not converged
  reel_speed: 0.1524              # m/s (the paper: 0.5 ft in 1 s)
  swing_speed: 0.2                # rad/s
  time_step_safety: 0.5           # RK4 step / its stability limit for the stiffest element

# Payload in the bucket (bucket body frame, m): empty by default.
payload: {mass: 0.0, cg: [0.12, 0.0, 0.0]}

# Which preset of artificial loads (artificial_loads_<name>) is used unless told otherwise.
default_artificial_loads: project

frames:
  world: origin on the ground on the swing axis; x horizontal outward along the boom at
    boom azimuth 0; y left; z up.  Azimuth a rotates boom point and fairlead about world z.
  body: reference point + axes; x toward the excavator (bucket front/lip), y left, z up when
    level.  cg and points are body-reference coordinates.  A body facing the excavator at
    azimuth 0 has yaw = pi.
  euler: intrinsic pitch about y, then roll about new x, then yaw about new z;
    R_body_to_world = Ry(pitch) Rx(roll) Rz(yaw)   [P eq. 11]
  carry_angle: angle of bucket body x above the horizontal, lip up positive

machine:
  boom_point: [5.73024, 0.0, 3.38328]       # (18.8, 0, 11.1) ft  [B, z as proposed]
  fairlead: [0.762, 0.0, 0.18288]          # (2.5, 0, 0.6) ft  [R]
  # Reeled ropes: free unstretched length = commanded length - reel offset.  The commanded
  # length is measured from the drum, so it includes rope inside the house / along the boom.
  hoist_reel_offset: 6.858   # 22.5 ft [G]
  drag_reel_offset: 0.24384    # 0.8 ft [G]

bodies:
  bucket:
    mass: 5.497523            # 0.3767 slug [T1]
    cg: [0.093208, 0.0, -0.020726]     # (0.3058, 0, -0.068) ft  (SL, BL, WL) [T1]
    inertia: [0.071234672, 0.085863948, 0.011944756]   # about CG, body axes: (0.05254, 0.06333, 0.00881) slug*ft^2 [T1]
    points:
      trunnion_left: [0.01524, 0.128016, -0.04572]   # (0.05, 0.42, -0.15) ft [G] lower hoist chain L
      trunnion_right: [0.01524, -0.128016, -0.04572]   # (0.05, -0.42, -0.15) ft [G] lower hoist chain R
      drag_hitch_left: [0.3048, 0.12192, -0.06096]   # (1, 0.4, -0.2) ft [G] drag chain L (front-bottom of cheek)
      drag_hitch_right: [0.3048, -0.12192, -0.06096]   # (1, -0.4, -0.2) ft [G] drag chain R
      arch: [0.21336, 0.0, 0.109728]   # (0.7, 0, 0.36) ft [G] dump rope end (front-top centre)
  spreader_bar:
    mass: 0.329822            # 0.0226 slug [T1]
    cg: [0.0, 0.0, 0.0]     # (0, 0, 0) ft  (SL, BL, WL) [T1]
    inertia: [0.004611137, 0.000033895, 0.004596223]   # about CG, body axes: (0.003401, 2.5e-05, 0.00339) slug*ft^2 [T1]
    points:
      upper_left: [0.0, 0.13716, 0.009144]   # (0, 0.45, 0.03) ft [R] upper hoist chain L
      upper_right: [0.0, -0.13716, 0.009144]   # (0, -0.45, 0.03) ft [R] upper hoist chain R
      lower_left: [0.0, 0.13716, -0.009144]   # (0, 0.45, -0.03) ft [R] lower hoist chain L
      lower_right: [0.0, -0.13716, -0.009144]   # (0, -0.45, -0.03) ft [R] lower hoist chain R
  hoist_cluster:
    mass: 0.338579            # 0.0232 slug [T1]
    cg: [0.0, 0.0, 0.0]     # (0, 0, 0) ft  (SL, BL, WL) [T1]
    inertia: [0.000065079, 0.000738921, 0.000691467]   # about CG, body axes: (4.8e-05, 0.000545, 0.00051) slug*ft^2 [T1]
    points:
      hoist_socket: [0.0, 0.0, 0.03048]   # (0, 0, 0.1) ft [R] hoist rope
      upper_chain_left: [0.0, 0.04572, -0.03048]   # (0, 0.15, -0.1) ft [R] upper hoist chain L
      upper_chain_right: [0.0, -0.04572, -0.03048]   # (0, -0.15, -0.1) ft [R] upper hoist chain R
      dump_sheave: [0.28956, 0.0, -0.09144]   # (0.95, 0, -0.3) ft [G] frictionless dump sheave (point model)
  drag_cluster:
    mass: 0.09092            # 0.00623 slug [T1]
    cg: [0.0, 0.0, 0.0]     # (0, 0, 0) ft  (SL, BL, WL) [T1]
    inertia: [0.000006779, 0.000029828, 0.000024405]   # about CG, body axes: (5e-06, 2.2e-05, 1.8e-05) slug*ft^2 [T1]
    points:
      drag_rope: [0.01524, 0.0, 0.0]   # (0.05, 0, 0) ft [R] drag rope
      drag_chain_left: [-0.01524, 0.024384, 0.0]   # (-0.05, 0.08, 0) ft [R] drag chain L
      drag_chain_right: [-0.01524, -0.024384, 0.0]   # (-0.05, -0.08, 0) ft [R] drag chain R
      dump_rope: [0.0, 0.0, 0.01524]   # (0, 0, 0.05) ft [R] dump rope (drag-cluster end)
  # NOTE bucket inertia [T1] violates the triangle inequality (Iyy > Ixx + Izz by 3%):
  # 0.06333 > 0.05254 + 0.00881 slug*ft^2; kept verbatim (irrelevant for statics).

# Rope segments.  n particles, n+1 equal elements; particle mass = mass_per_length * L/(n+1);
# the half-element masses at each end are lumped on the attached body point (dropped at fixed
# machine points).  For reeled ropes L is the current free length (commanded - offset);
# table_length is the paper's 'total rope length' [T2] and is informational only.
# Static element law: T = (ea_static / L_e) * max(0, |d| - L_e).  Dynamic standard linear solid
# [P eq. 3]: spring ea_static in parallel with a Maxwell arm (spring ea_dynamic_arm in series with
# a dashpot), relaxation time tau = c/k_arm:  T + tau*dT/dt = k_s*(s - L) + tau*(k_s + k_arm)*ds/dt
# while taut (k = EA/L_e), T decays to 0 when slack.
# Stiffness: ropes EA 20000 lbf = 88964.432 N, chains EA 100000 lbf = 444822.16 N [R].
# Hoist/drag ropes are 1/2 in rope, dump rope 1/4 in rope, chains 3/8 in closed-link chain [P].
ropes:
  hoist_rope:
    from: machine.boom_point
    to: hoist_cluster.hoist_socket
    particles: 10            # [T2]
    mass_per_length: 0.067511   # 0.00141 slug/ft [T2]
    length: {reeled: hoist}   # free length = commanded hoist length - hoist_reel_offset
    table_length: 6.096     # 20 ft 'total rope length' [T2], informational
    ea_static: 88964.432       # 20000 lbf [R]
    ea_dynamic_arm: 88964.432  # = ea_static [R]
    relaxation_time: 0.01     # s [R]
  upper_hoist_chain_left:
    from: hoist_cluster.upper_chain_left
    to: spreader_bar.upper_left
    particles: 3            # [T2]
    mass_per_length: 0.557805   # 0.01165 slug/ft [T2]
    length: 0.27941        # 0.9167 ft [T2]
    ea_static: 444822.16       # 100000 lbf [R]
    ea_dynamic_arm: 444822.16  # = ea_static [R]
    relaxation_time: 0.01     # s [R]
  upper_hoist_chain_right:
    from: hoist_cluster.upper_chain_right
    to: spreader_bar.upper_right
    particles: 3            # [T2]
    mass_per_length: 0.557805   # 0.01165 slug/ft [T2]
    length: 0.27941        # 0.9167 ft [T2]
    ea_static: 444822.16       # 100000 lbf [R]
    ea_dynamic_arm: 444822.16  # = ea_static [R]
    relaxation_time: 0.01     # s [R]
  lower_hoist_chain_left:
    from: spreader_bar.lower_left
    to: bucket.trunnion_left
    particles: 2            # [T2]
    mass_per_length: 0.557805   # 0.01165 slug/ft [T2]
    length: 0.17145        # 0.5625 ft [T2]
    ea_static: 444822.16       # 100000 lbf [R]
    ea_dynamic_arm: 444822.16  # = ea_static [R]
    relaxation_time: 0.01     # s [R]
  lower_hoist_chain_right:
    from: spreader_bar.lower_right
    to: bucket.trunnion_right
    particles: 2            # [T2]
    mass_per_length: 0.568099   # 0.011865 slug/ft [T2] -- [T2] prints 0.011865 for the RIGHT lower chain only (left: 0.01165); kept verbatim: possibly an OCR/typesetting slip, but it is the rig's only L/R mass asymmetry
    length: 0.17145        # 0.5625 ft [T2]
    ea_static: 444822.16       # 100000 lbf [R]
    ea_dynamic_arm: 444822.16  # = ea_static [R]
    relaxation_time: 0.01     # s [R]
  drag_chain_left:
    from: bucket.drag_hitch_left
    to: drag_cluster.drag_chain_left
    particles: 5            # [T2]
    mass_per_length: 0.557805   # 0.01165 slug/ft [T2]
    length: 0.59055        # 1.9375 ft [T2]
    ea_static: 444822.16       # 100000 lbf [R]
    ea_dynamic_arm: 444822.16  # = ea_static [R]
    relaxation_time: 0.01     # s [R]
  drag_chain_right:
    from: bucket.drag_hitch_right
    to: drag_cluster.drag_chain_right
    particles: 5            # [T2]
    mass_per_length: 0.557805   # 0.01165 slug/ft [T2]
    length: 0.59055        # 1.9375 ft [T2]
    ea_static: 444822.16       # 100000 lbf [R]
    ea_dynamic_arm: 444822.16  # = ea_static [R]
    relaxation_time: 0.01     # s [R]
  drag_rope:
    from: drag_cluster.drag_rope
    to: machine.fairlead
    particles: 6            # [T2]
    mass_per_length: 0.067511   # 0.00141 slug/ft [T2]
    length: {reeled: drag}   # free length = commanded drag length - drag_reel_offset
    table_length: 3.048     # 10 ft 'total rope length' [T2], informational
    ea_static: 88964.432       # 20000 lbf [R]
    ea_dynamic_arm: 88964.432  # = ea_static [R]
    relaxation_time: 0.01     # s [R]
  dump_rope:
    from: drag_cluster.dump_rope
    to: bucket.arch
    via: hoist_cluster.dump_sheave   # frictionless sheave: one rope, free to slide
    particles: 5            # [T2]
    particles_split: [3, 2]  # fixed bead count on (from->via, via->to) sides [R]
    mass_per_length: 0.072778   # 0.00152 slug/ft [T2]
    length: 1.088136        # 3.57 ft [T2]
    ea_static: 88964.432       # 20000 lbf [R]
    ea_dynamic_arm: 88964.432  # = ea_static [R]
    relaxation_time: 0.01     # s [R]

# Paper preset of the artificial settling loads [T3], verbatim, converted to SI.
# Interpretation (the paper does not print the factor units): quadratic 'fluid' damping
#   F = -f_T * force_factor * |v| * v,  clamped to min_force <= |F| <= max_force
#   M = -f_T * moment_factor * |w| * w, clamped to min_moment <= |M| <= max_moment
# so force_factor is lbf*s^2/ft^2 -> kg/m (x 47.880259) and moment_factor is
# ft*lbf*s^2 -> kg*m^2 (x 1.3558179).  If the project reads the factor as LINEAR damping
# (lbf*s/ft), use force_factor_us * 14.593903 N*s/m instead; original values are kept
# under *_us so either reading can be rebuilt.  f_T is the 0..1 time blend of Figure 5.
artificial_loads_paper:
  applies_to: {ropes: every particle of the segment, bodies: mass centre translation + rotation}
  drag_rope:
    force_factor: 12.0658253     # 0.252 [T3]
    force_factor_us: 0.252
    max_force: 784.66629        # 176.4 lb
    min_force: 0.0013345        # 0.0003 lb
    moment_factor: null  # N/A [T3]
  dump_rope:
    force_factor: 3.7825405     # 0.079 [T3]
    force_factor_us: 0.079
    max_force: 239.75914        # 53.9 lb
    min_force: 0.0004448        # 0.0001 lb
    moment_factor: null  # N/A [T3]
  hoist_rope:
    force_factor: 12.7361489     # 0.266 [T3]
    force_factor_us: 0.266
    max_force: 806.46258        # 181.3 lb
    min_force: 0.0013345        # 0.0003 lb
    moment_factor: null  # N/A [T3]
  drag_chain_left:
    force_factor: 19.3053205     # 0.4032 [T3]
    force_factor_us: 0.4032
    max_force: 1220.59201        # 274.4 lb
    min_force: 0.0017793        # 0.0004 lb
    moment_factor: null  # N/A [T3]
  upper_hoist_chain_right:
    force_factor: 12.4009871     # 0.259 [T3]
    force_factor_us: 0.259
    max_force: 784.66629        # 176.4 lb
    min_force: 0.0013345        # 0.0003 lb
    moment_factor: null  # N/A [T3]
  upper_hoist_chain_left:
    force_factor: 12.4009871     # 0.259 [T3]
    force_factor_us: 0.259
    max_force: 784.66629        # 176.4 lb
    min_force: 0.0013345        # 0.0003 lb
    moment_factor: null  # N/A [T3]
  drag_chain_right:
    force_factor: 19.2957445     # 0.403 [T3]
    force_factor_us: 0.403
    max_force: 1220.59201        # 274.4 lb
    min_force: 0.0017793        # 0.0004 lb
    moment_factor: null  # N/A [T3]
  lower_hoist_chain_right:
    force_factor: 11.3955017     # 0.238 [T3]
    force_factor_us: 0.238
    max_force: 719.27743        # 161.7 lb
    min_force: 0.0008896        # 0.0002 lb
    moment_factor: null  # N/A [T3]
  lower_hoist_chain_left:
    force_factor: 11.3955017     # 0.238 [T3]
    force_factor_us: 0.238
    max_force: 719.27743        # 161.7 lb
    min_force: 0.0008896        # 0.0002 lb
    moment_factor: null  # N/A [T3]
  bucket:
    force_factor: 2.3461327     # 0.049 [T3]
    force_factor_us: 0.049
    max_force: 1374.01117        # 308.89 lb
    min_force: 0.167698        # 0.0377 lb
    moment_factor: 1.2960263    # 0.9559 [T3]
    moment_factor_us: 0.9559
    max_moment: 1790.89992       # 1320.9 ft*lb
    min_moment: 0.0       # 0 ft*lb
  spreader_bar:
    force_factor: 0.1388528     # 0.0029 [T3]
    force_factor_us: 0.0029
    max_force: 82.42555        # 18.53 lb
    min_force: 0.0102309        # 0.0023 lb
    moment_factor: 0.0709093    # 0.0523 [T3]
    moment_factor_us: 0.0523
    max_moment: 98.56796       # 72.7 ft*lb
    min_moment: 0.0       # 0 ft*lb
  drag_cluster:
    force_factor: 0.004788     # 0.0001 [T3]
    force_factor_us: 0.0001
    max_force: 22.73041        # 5.11 lb
    min_force: 0.0026689        # 0.0006 lb
    moment_factor: 0.0004067    # 0.0003 [T3]
    moment_factor_us: 0.0003
    max_moment: 0.67791       # 0.5 ft*lb
    min_moment: 0.0       # 0 ft*lb
  hoist_cluster:
    force_factor: 0.1484288     # 0.0031 [T3]
    force_factor_us: 0.0031
    max_force: 84.60517        # 19.02 lb
    min_force: 0.0102309        # 0.0023 lb
    moment_factor: 0.0115245    # 0.0085 [T3]
    moment_factor_us: 0.0085
    max_moment: 15.99865       # 11.8 ft*lb
    min_moment: 0.0       # 0 ft*lb
  # [T3] prints 0.4032 (left) vs 0.403 (right) drag-chain force factor; kept verbatim.
  time_factor: {ramp_up: 0.3, ramp_down: 0.3, while_moving: 0.0}   # s, s, -  (Figure 5 shape)

# The project's preset: mass-proportional linear damping (|F| = rate * m * |v|, 1/s) on every
# particle and body, inertia-proportional on rotation.  No dry-friction floor, so the residual
# decays exponentially to zero and the accepted state needs no second settle once f_T is off.
# Rates tuned to minimise the simulated time to rest of the paper's example (see README).
artificial_loads_project:
  default: {damping_rate: 6.0, angular_damping_rate: 6.0}
  time_factor: {ramp_up: 0.05, ramp_down: 0.05, while_moving: 1.0}

paper_reference:
  example:                      # [P] Figures 6-8
    azimuth: 0.0
    hoist: 8.001                  # 26.25 ft
    drag: [4.60248, 4.45008, 4.29768, 4.14528, 3.99288]   # 15.1, 14.6, 14.1, 13.6, 13.1 ft
    carry_angle_reported_deg: [-65, -50, -34, -17, -3]   # 'about', read from the text
    carry_angle_reported: [-1.134464, -0.872665, -0.593412, -0.296706, -0.05236]
    procedure: drag reduced 0.5 ft in 1 s, then held 10 s, repeated; at t = -19 s all ropes slightly slack
    notes: lateral motion is small and caused only by non-symmetric mass properties
  pose_chart:                   # [P] Figures 11-14; hoist fixed, drag stepped through its range
    drag_range: [3.3528, 4.572]   # 11 .. 15 ft (axis of Figure 14)
    cycles:
      - {name: I, hoist: 9.4488, drag_range: [3.3528, 4.572], points: 16, max_position_error: 0.07874, max_carry_error: 0.087266}   # 31 ft, 16 points, 3.1 in, 5 deg
      - {name: II, hoist: 8.77824, drag_range: [3.3528, 4.572], points: 11, max_position_error: 0.05588, max_carry_error: 0.087266}   # 28.8 ft, 11 points, 2.2 in, 5 deg
      - {name: III, hoist: 8.19912, drag_range: [3.3528, 4.572], points: 8, max_position_error: 0.08128, max_carry_error: 0.139626}   # 26.9 ft, 8 points, 3.2 in, 8 deg
  accuracy_vs_measurement:      # [P]
    position: 0.08128           # 3.2 in, all cycles
    carry_angle_cycles_I_II: 0.087266    # 5 deg
    carry_angle_cycle_III: 0.139626      # 8 deg
  assembled_weight: 106.7573          # 24 lbf [P] (Tables 1+2 sum to ~17.9 lbf with table rope lengths)
