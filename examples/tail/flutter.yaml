# Horizontal + vertical tail (seed section III.B, Figs. 15-18): flutter from coupled time responses
# at constant Mach number, the dynamic pressure varied (the density held at its sea-level value, the
# speed varied: the equivalent air speed is the true one, KEAS in the outputs), for two models of one
# structure: the combined model (the two-block case steady_M090.yaml at each point's Mach number) and
# the horizontal-tail-only model (the one-block steady_ht_only_M090.yaml), whose fin, rudder and
# vertical fuselage plate move in the same modes (same mass, damping and stiffness) but carry no
# aerodynamic forces (seed). The 29 MYSTRAN modes of structure/ (python make_structure.py writes
# structure/modes.h5) are splined by the parts of structure/structure.yaml, each onto its own surface
# (README.md). Outputs: OUTDIR/combined/ and OUTDIR/ht_only/.
name: tail_flutter
models:
  - {name: combined, case: steady_M090.yaml}
  - {name: ht_only, case: steady_ht_only_M090.yaml, exclude: [vfus, fin, rudder]}
structure:
  source: structure/modes.h5
  parts: structure/structure.yaml     # length_scale 1.6 m per root chord from there
  structural_g: 0.0
flutter:
  # the bracket starts at 200 m/s (389 KEAS): on a coarse grid our tail's damping changes sign between
  # 175 and 200 m/s (combined) and 150 and 200 m/s (horizontal tail only) at M = 0.90 (README.md); the
  # seed's 1294.0 KEAS (M = 0.90) and 1365.9 KEAS (M = 0.95) are for its own, unpublished structure
  points:
    - {mach: 0.50, density: 1.225, velocity_guess: 200.0}
    - {mach: 0.70, density: 1.225, velocity_guess: 200.0}
    - {mach: 0.85, density: 1.225, velocity_guess: 200.0}
    - {mach: 0.90, density: 1.225, velocity_guess: 200.0}
    - {mach: 0.95, density: 1.225, velocity_guess: 200.0}
  steps_per_period: 12   # of the highest mode kept (102.4 Hz): dt_s = 0.81 ms, dt = 0.10 c_r/U at 200 m/s
  periods: 6.0           # of the lowest mode (10.2 Hz): 722 steps per response; 3-4 periods do not resolve the flutter mode from its neighbours 2 Hz away, 5-8 agree (README.md)
  max_inner: 12
  # the linear cross-check (--aero dlm, M < 1): 16 strips per root chord of span (12 per tail, 16 on the
  # fin), 12 chordwise boxes (a box edge on the rudder's hinge line at 75 % chord)
  dlm: {n_span: 16, n_chord: 12}
  excite_mode: 3         # the horizontal tails' antisymmetric bending with rotation on the pivots
output:
  title: "Horizontal + vertical tail: flutter at constant Mach number"
