# Horizontal + vertical tail (seed section III.B, Figs. 15-18): flutter of the combined model from
# coupled time responses at constant Mach number, the dynamic pressure varied (the density held at
# its sea-level value, the speed varied: the equivalent air speed is the true one, KEAS in the
# outputs). The aerodynamics are the two-block case steady_M090.yaml at each point's Mach number;
# the 29 MYSTRAN modes of structure/ (python make_structure.py writes structure/modes.h5) are splined
# by the parts of structure/structure.yaml, each onto its own surface (README.md).
# The horizontal-tail-only model: flutter_ht_only.yaml. The speed brackets start at the seed's
# flutter points (1294.0 KEAS at M = 0.90, 1365.9 KEAS at M = 0.95); ours is another structure.
name: tail_flutter
case: steady_M090.yaml
structure:
  source: structure/modes.h5
  parts: structure/structure.yaml     # length_scale 1.6 m per root chord from there
  structural_g: 0.0
flutter:
  points:
    - {mach: 0.85, density: 1.225, velocity_guess: 665.7}
    - {mach: 0.90, density: 1.225, velocity_guess: 665.7}   # 1294.0 KEAS
    - {mach: 0.95, density: 1.225, velocity_guess: 702.7}   # 1365.9 KEAS
  steps_per_period: 12   # of the highest mode kept (102.4 Hz): dt_s = 0.81 ms, dt = 0.34 c_r/U at 666 m/s
  periods: 3.0           # of the lowest mode (10.2 Hz): 362 steps per response
  max_inner: 12
  excite_mode: 3         # the horizontal tails' antisymmetric bending with rotation on the pivots
output:
  title: "Horizontal + vertical tail: flutter at constant Mach number"
