# AGARD 445.6 weakened model 3, steady at M = 0.96, alpha = 0 (symmetric: CL = 0, upper = lower Cp).
name: agard445_steady
flow:
  mach: 0.96
  alpha_deg: 0.0
geometry:
  planform: agard445
  section: NACA 65A004
grid:
  n_chord: 40
  n_span: 16
  dz0: 0.02
  x_upstream: 10
  x_downstream: 15
  z_far: 10
run:
  kind: steady
  steady:
    max_iter: 1500
    tol: 1.0e-5
output:
  sections: [0.18, 0.51, 0.72]
