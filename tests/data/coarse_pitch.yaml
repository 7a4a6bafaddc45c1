# The AGARD 445.6 wing pitching, coarse (10 x 5 wing cells): a forced run's files and progress in
# seconds. Tests change run.steady.max_iter, run.steps_per_cycle and run.cycles to their needs.
name: pitch
flow: {mach: 0.8}
geometry: {planform: agard445, section: NACA 65A004}
grid: {n_chord: 10, n_span: 5, dz0: 0.06, x_upstream: 4, x_downstream: 5, z_far: 4, y_outboard: 1.0}
run:
  kind: forced
  steady: {max_iter: 100}
  motion: {kind: pitch, amplitude_deg: 0.5, reduced_frequency: 0.2}
  steps_per_cycle: 16
  cycles: 1
output: {plots: false}
