# F-5 wing (seed section III.A): full-span AR 3.16, taper 0.28, LE sweep 31.9 deg, NACA 65A004.8,
# M = 0.90, alpha_0 = 0, pitching alpha_m = 0.109 deg at k = 0.137 (k = omega c_r / (2U)).
# Pitch axis: taken at 50 % of the root chord from the root leading edge (axis_x: 0.5 root chords);
# the NLR test axis is not given in the seed, so this is our stated choice.
name: f5wing_pitch
flow:
  mach: 0.90
  alpha_deg: 0.0
geometry:
  planform: f5
  section: NACA 65A004.8
grid:
  n_chord: 40
  n_span: 16
  dz0: 0.02
run:
  kind: forced
  steady:
    max_iter: 1500
  motion:
    kind: pitch
    axis_x: 0.5
    amplitude_deg: 0.109
    reduced_frequency: 0.137
  time_order: 2
  steps_per_cycle: 80
  cycles: 3
  harmonic_cycles: 1
  max_inner: 12
  inner_tol: 1.0e-3
output:
  sections: [0.18, 0.51, 0.72]
