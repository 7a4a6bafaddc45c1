# Thin-plate tail of the seed's kind (Kim et al., J. Aircraft, doi 10.2514/1.34824, sec. III.B) as
# flat panels for the non-planar steady lattice (aerotsd.linear.nonplanar). Lengths in horizontal-
# tail root chords; global frame x aft, y right, z up; origin at the horizontal tails' root leading
# edge line on the plane of symmetry.
#
# From the seed: horizontal tails aspect ratio 2.42, taper 0.20, LE sweep 45 deg; fin aspect ratio
# 2.63, taper 0.30, LE sweep 43 deg, root chord 1.20; fin root LE 0.33 ahead of the horizontal
# tail's. The choices where the seed is silent are those of the TSD tail (examples/tail/README.md),
# so that both methods see one geometry: a horizontal fuselage plate 0.4 wide, chord 1, between
# the tail roots; a vertical fuselage plate, chord 1.2, from the interface plane z = 0.15 of the
# TSD's two blocks up to the fin root at z = 0.35 (the TSD has no vertical surface below the
# interface plane, so neither has the lattice); aspect ratios by the full-span formula,
#   horizontal tails: (2 s)^2 / (2 s (1 + 0.2) / 2)  ->  s = 2.42 * 0.3 = 0.726 per tail,
#   fin (with its mirror image): (2 h)^2 / (2 h (1.2 + 0.36) / 2)  ->  h = 2.63 * 0.39 = 1.025700,
# tip LE offsets s tan 45 deg = 0.726 and h tan 43 deg = 0.956481 (fin tip LE x = 0.626481).
# Each surface is given root -> tip, so the left tail and the left plate half have normal -z
# (n = e_x x span direction), the fin and the vertical plate normal -y.
# Box edges match along the shared edges: tail root / plate edge (chord 1, 8 uniform boxes),
# vertical plate top / fin root (chord 1.2, 8 uniform boxes); the plate's two halves meet on y = 0
# under the vertical plate; the vertical plate's foot is 0.15 above it.
horizontal_block: [ht_left, plate_left, plate_right, ht_right]
horizontal_tails: [ht_left, ht_right]
fin: [fin]
roll_point: [0.0, 0.0, 0.0]
panels:
  - {name: ht_right,    root_le: [0.0, 0.2, 0.0],  root_chord: 1.0, tip_le: [0.726, 0.926, 0.0],  tip_chord: 0.2,  n_span: 12, n_chord: 8}
  - {name: ht_left,     root_le: [0.0, -0.2, 0.0], root_chord: 1.0, tip_le: [0.726, -0.926, 0.0], tip_chord: 0.2,  n_span: 12, n_chord: 8}
  - {name: plate_right, root_le: [0.0, 0.0, 0.0],   root_chord: 1.0, tip_le: [0.0, 0.2, 0.0],     tip_chord: 1.0,  n_span: 3,  n_chord: 8}
  - {name: plate_left,  root_le: [0.0, 0.0, 0.0],   root_chord: 1.0, tip_le: [0.0, -0.2, 0.0],    tip_chord: 1.0,  n_span: 3,  n_chord: 8}
  - {name: plate_vertical, root_le: [-0.33, 0.0, 0.15], root_chord: 1.2, tip_le: [-0.33, 0.0, 0.35], tip_chord: 1.2,  n_span: 3,  n_chord: 8}
  - {name: fin,         root_le: [-0.33, 0.0, 0.35], root_chord: 1.2, tip_le: [0.626481, 0.0, 1.375700], tip_chord: 0.36, n_span: 10, n_chord: 8}
