# Thin-plate tail of the seed's kind (Kim et al., J. Aircraft, doi 10.2514/1.34824, sec. III.B) as
# flat panels for the non-planar steady lattice (aerotsd.linear.nonplanar). Lengths in horizontal-
# tail root chords; global frame x aft, y right, z up; origin at the horizontal tails' root leading
# edge line on the plane of symmetry.
#
# From the seed: horizontal tails aspect ratio 2.42, taper 0.20, LE sweep 45 deg; fin aspect ratio
# 2.63, taper 0.30, LE sweep 43 deg, root chord 1.20; fin root LE 0.33 ahead of the horizontal
# tail's. Our choices (the seed does not give them): a horizontal fuselage plate 0.5 wide, chord 1,
# between the tail roots; a vertical fuselage plate 0.3 high, chord 1.2, from the horizontal plate
# up to the fin root; aspect ratios defined as
#   horizontal tails: (span of the two tails, plate excluded)^2 / (area of the two tails)
#     = (2 s)^2 / (2 s (1 + 0.2) / 2)  ->  s = 2.42 * 0.3 = 0.726 per tail,
#   fin: span^2 / area = h^2 / (h (1.2 + 0.36) / 2)  ->  h = 2.63 * 0.78 = 2.0514,
# tip LE offsets s tan 45 deg = 0.726 and h tan 43 deg = 1.912961 (fin tip LE x = -0.33 + 1.912961).
# Each surface is given root -> tip, so the left tail and the left plate half have normal -z
# (n = e_x x span direction), the fin and the vertical plate normal -y.
# Box edges match along the shared edges: tail root / plate edge (chord 1, 8 uniform boxes),
# vertical plate top / fin root (chord 1.2, 8 uniform boxes); the plate's two halves meet on y = 0
# under the vertical plate.
horizontal_block: [ht_left, plate_left, plate_right, ht_right]
horizontal_tails: [ht_left, ht_right]
fin: [fin]
roll_point: [0.0, 0.0, 0.0]
panels:
  - {name: ht_right,    root_le: [0.0, 0.25, 0.0],  root_chord: 1.0, tip_le: [0.726, 0.976, 0.0],  tip_chord: 0.2,  n_span: 12, n_chord: 8}
  - {name: ht_left,     root_le: [0.0, -0.25, 0.0], root_chord: 1.0, tip_le: [0.726, -0.976, 0.0], tip_chord: 0.2,  n_span: 12, n_chord: 8}
  - {name: plate_right, root_le: [0.0, 0.0, 0.0],   root_chord: 1.0, tip_le: [0.0, 0.25, 0.0],     tip_chord: 1.0,  n_span: 3,  n_chord: 8}
  - {name: plate_left,  root_le: [0.0, 0.0, 0.0],   root_chord: 1.0, tip_le: [0.0, -0.25, 0.0],    tip_chord: 1.0,  n_span: 3,  n_chord: 8}
  - {name: plate_vertical, root_le: [-0.33, 0.0, 0.0], root_chord: 1.2, tip_le: [-0.33, 0.0, 0.3], tip_chord: 1.2,  n_span: 3,  n_chord: 8}
  - {name: fin,         root_le: [-0.33, 0.0, 0.3], root_chord: 1.2, tip_le: [1.582961, 0.0, 2.3514], tip_chord: 0.36, n_span: 16, n_chord: 8}
