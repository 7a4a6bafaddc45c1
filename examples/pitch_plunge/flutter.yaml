# Rigid rectangular NACA 0012 wing (chord 1 m, semispan 2 m, root on the wall) on a pitch-and-plunge
# mount: two modes of 3.4 and 5.2 Hz (make_modes.py writes modes.csv and prints the masses below).
# Point 1: M = 0.5 at the ISA density of 10000 m, speed varied (the grid and step studies of
# README.md); point 2: a matched point, M = 0.6, the ISA altitude varied (V = M a(h)).
name: pitch_plunge_flutter
geometry:
  planform: {root_chord: 1.0, tip_chord: 1.0, semispan: 2.0}   # m
  section: NACA 0012
grid:                 # within 1 % of the grid-converged flutter speed (README.md)
  n_chord: 36
  n_span: 15
  dz0: 0.0138889      # 0.5 / n_chord root chords
steady:
  max_iter: 3000
  tol: 1.0e-5
structure:
  source: modes.csv
  generalized_masses: [248.4844761403, 106.3656699553]   # kg (make_modes.py)
  frequencies_hz: [3.4, 5.2]
  structural_g: 0.0
flutter:
  points:
    - {mach: 0.5, altitude_m: 10000.0}
    - {mach: 0.6, altitude_m: 10000.0, search: matched}
