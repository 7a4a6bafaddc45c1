# AGARD 445.6 weakened model 3: flutter boundary from coupled time responses (aerotsd flutter).
# The experimental points (Yates 1987, data/agard445/flutter_experiment.csv) at their density and
# mass ratio; the speed bracket starts at the measured speed and is expanded / refined on the
# computed damping only. See README.md in this folder for what to expect.
name: agard445_flutter
geometry:
  planform: agard445
  section: NACA 65A004
grid:
  n_chord: 36
  n_span: 18
  dz0: 0.0138889     # 0.5 / n_chord root chords (grid study: README.md)
steady:
  max_iter: 6000
  tol: 1.0e-5
structure:
  source: cupydo     # CUPyDO shapes and generalised masses ...
  frequencies_hz: [9.5992, 38.1650, 48.3482, 91.5448]   # ... with Yates' FE frequencies (structure.md), as the seed used
  structural_g: 0.0
flutter:
  points: experiment
  experiment: data:agard445/flutter_experiment.csv   # Yates 1987 (PROVENANCE.md in the package data)
  experiment_label: experiment (Yates 1987)
  b_s: 0.27935           # root semichord, m: flutter speed index V / (b_s omega_alpha sqrt(mu))
  omega_alpha: 239.3     # measured first torsion, rad/s (38.1 Hz)
  mach: [0.499, 0.678, 0.901, 0.954, 0.960, 1.072, 1.141]
  steps_per_period: 12   # of the highest mode kept (91.54 Hz): dt = 0.50 c_r/U at 309 m/s, 344 steps
  steps_per_period_supersonic: 24   # M >= 1: first-order upwinded time terms (README)
  periods: 3.0           # of the lowest mode (9.60 Hz): about 4 periods of the flutter mode
  max_inner: 12          # two cycles of the coupling's 6 dual-time pseudo steps
  growth: 1.1
  damping_tol: 1.0e-3
  speed_rtol: 5.0e-3
  dlm: {k_min: 0.05, k_max: 1.2}   # the sweep of the DLM table in the top-level README
output:
  title: "AGARD 445.6 weakened model 3: flutter boundary"
