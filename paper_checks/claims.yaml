# The published values being checked: the only numbers typed in from the paper.
# Each claim: what it says (a template: {KEY} is the entry's value, {map.KEY} its
# return map's in the config, so no number is typed twice), where, how it is measured
# (kind; the keys each kind takes are paper_checks.claims.KINDS, and no other key is
# allowed), the published value per configuration, the rounding of the printed
# number, and the reason for the tolerance. The tolerance used is rounding + the largest change of the measured
# value across the config's `readings.noise` (a measured sensitivity). The coordinates a
# published value was read at go with it: the protocol of a stable cell (every claim on
# stable cells), the grid (the claims counted in its cells) and the return map's spec (the
# claims on Fig. 7 and 8); a study at others has the claim not evaluated.
C1:
  claim: "speed range at k~10% = {k_tilde}, jcurve beta0 = 115 deg"
  where: "§3.3, Fig. 5a"
  kind: speed_range
  # what a stable cell is in the paper (§2.3): 50 apex-to-apex steps survived, the
  # first from a 1 m apex; every claim on stable cells is judged on that alone
  protocol: &paper_protocol {max_steps: 50, y0: 1.0}
  k_tilde: 41.2698
  published: {jcurve-115: [5, 76]}
  paper_sweep: [5, 92]  # §2.4: the paper swept 5 to 92 m/s
  units: m/s
  rounding: 0
  reason: "speeds are whole m/s, and k~ is measured at its own grid node (never the nearest row), so an exact match is expected"
C2:
  claim: "speed range at k~10% = {k_tilde}, SLIP"
  where: "§3.3, Fig. 5a"
  kind: speed_range
  protocol: *paper_protocol
  k_tilde: 41.2698
  published: {slip: [5, 27]}
  paper_sweep: [5, 92]  # §2.4: the paper swept 5 to 92 m/s
  units: m/s
  rounding: 0
  reason: "speeds are whole m/s, and k~ is measured at its own grid node (never the nearest row), so an exact match is expected"
C3:
  claim: "speed range at k~10% = {k_tilde}, constant knee spring beta0 = 115 deg"
  where: "§3.3, Fig. 5a"
  kind: speed_range
  protocol: *paper_protocol
  k_tilde: 41.2698
  published: {constant-115: [5, 19]}
  paper_sweep: [5, 92]  # §2.4: the paper swept 5 to 92 m/s
  units: m/s
  rounding: 0
  reason: "speeds are whole m/s, and k~ is measured at its own grid node (never the nearest row), so an exact match is expected"
C4:
  claim: "highest stable speed of the jcurve leg, beta0 = 115 / 165 deg"
  where: "§2.4"
  kind: highest_speed
  protocol: *paper_protocol
  published: {jcurve-115: 92, jcurve-165: 40}
  units: m/s
  rounding: 0
  # §2.4: 92 and 40 m/s are the highest speeds of stable running the paper found, and it
  # chose its sweeps (5-92, 5-40 m/s) by them; a study stopping at 92 m/s cannot confirm
  # the 92 (the leg may run faster), so the paper's study sweeps above it
  reason: "whole m/s; a highest stable speed at the top of a sweep is only a lower bound, so 92 m/s is judged only on a sweep above it"
C5:
  claim: "lowest stable speed of the jcurve leg, beta0 = 115 deg"
  where: "§2.4"
  kind: lowest_speed
  protocol: *paper_protocol
  published: {jcurve-115: 5}
  units: m/s
  rounding: 0
  # §2.4: "5 m/s is the minimum speed of stable running"; the paper's study sweeps below it
  reason: "whole m/s; a lowest stable speed at the bottom of a sweep is only an upper bound, so 5 m/s is judged only on a sweep below it"
C6:
  claim: "alpha1, alpha2 at {v0} m/s (jcurve 115, SLIP, constant 115)"
  where: "§3.3, Fig. 5b"
  kind: alpha_widths
  protocol: *paper_protocol
  v0: 29
  # the grid the published values were read on (64 x 64, read from the published values:
  # docs/methods.md §3); C6-C10 are judged on it alone, never across grids
  grid: &paper_grid {k_min: 0, k_max: 50, n_k: 64, alpha_min: 30, alpha_max: 90, n_alpha: 64}
  published: {jcurve-115: [11.43, 7.62], slip: [3.8, 3.8], constant-115: [0, 0]}
  units: deg
  rounding: {jcurve-115: 0.005, slip: 0.05, constant-115: 0.005}
  reason: "printed with two decimals (SLIP's 3.8 with one); one grid cell is the alpha0 spacing"
C7:
  claim: "alpha1, alpha2 at {v0} m/s (jcurve 115, jcurve 165)"
  where: "§3.3, Fig. 5b"
  kind: alpha_widths
  protocol: *paper_protocol
  v0: 40
  grid: *paper_grid
  published: {jcurve-115: [9.52, 7.62], jcurve-165: [0.95, 0.95]}
  units: deg
  rounding: 0.005
  reason: "printed with two decimals; one grid cell is the alpha0 spacing"
C8:
  claim: "stable cells at {v0} m/s (jcurve 115, SLIP, constant 115)"
  where: "§3.3, Fig. 5c, Fig. 6"
  kind: stable_cells
  protocol: *paper_protocol
  v0: 29
  grid: *paper_grid
  published: {jcurve-115: 247, slip: 16, constant-115: 0}
  units: cells
  rounding: 0
  reason: "a count of grid cells: exact, beyond the cells the noise readings measurably move"
C9:
  claim: "stable cells at {v0} m/s (jcurve 115, jcurve 165)"
  where: "§3.3, Fig. 5c, Fig. 6"
  kind: stable_cells
  protocol: *paper_protocol
  v0: 36
  grid: *paper_grid
  published: {jcurve-115: 205, jcurve-165: 10}
  units: cells
  rounding: 0
  reason: "a count of grid cells: exact, beyond the cells the noise readings measurably move"
C10:
  claim: "minimum k~10% at {v0} m/s (jcurve 115, SLIP, constant 115: none)"
  where: "§4 (Running at High Speed)"
  kind: minimum_k_tilde
  protocol: *paper_protocol
  v0: 29
  grid: *paper_grid
  published: {jcurve-115: 18.25, slip: 44.44, constant-115: null}
  units: "1"
  rounding: 0.005
  reason: "k~ grid values printed with two decimals; null means no stable cell"
Q1:
  claim: "Fig. 4: for dl/l0 below {compression_split} the jcurve force is below SLIP and constant, above from {compression_split} to {compression_max}; beta0 ({beta0} deg) ordering in each subinterval (§3.1 and §3.2 disagree: both tested)"
  where: "§3.1, §3.2, Fig. 4"
  kind: force_ordering
  beta0: [115, 140, 165]
  compression_split: 0.1     # the normalisation's reference compression (§3.1)
  compression_max: 0.3       # where the J spring is fully compressed (eq. 14)
  published: true
  rounding: 0
  reason: "a yes/no statement on curves computed in closed form"
Q2:
  claim: "at {speeds} m/s jcurve 115 has the smallest stable region of the three models ({configurations})"
  where: "§3.3, Fig. 5c"
  kind: smallest_region
  protocol: *paper_protocol
  speeds: [5, 10]
  configurations: [jcurve-115, slip, constant-115]
  published: true
  rounding: 0
  reason: "a yes/no statement on counts at every whole speed in the interval"
Q3:
  claim: "at {speeds} m/s (the paper: from the lower bound up) jcurve 115 has the largest stable region ({configurations})"
  where: "§3.3, Fig. 5c"
  kind: largest_region
  protocol: *paper_protocol
  speeds: [17, 92]
  configurations: [jcurve-115, slip, constant-115]
  published: true
  rounding: 0
  reason: "yes/no at every whole speed from 17 m/s to the top of the paper's sweep (its \"and above\")"
Q4:
  claim: "at every speed in {speeds} m/s the jcurve minimum k~ is below the other two models' ({configurations})"
  where: "§3.3"
  kind: lowest_k_min
  protocol: *paper_protocol
  speeds: [7, 40]
  configurations: [jcurve-115, slip, constant-115]
  published: true
  rounding: 0
  reason: "yes/no at every whole speed; a model with no stable cell has no minimum, which counts as higher"
Q5:
  claim: "at {speeds} m/s jcurve 115 has the widest alpha1 and alpha2 ({configurations})"
  where: "§3.3, Fig. 5b"
  kind: widest_alpha
  protocol: *paper_protocol
  speeds: [25, 40]
  configurations: [jcurve-115, slip, constant-115]
  published: true
  rounding: 0
  reason: "yes/no at every whole speed (ties count as widest)"
Q6:
  claim: "at high speed a smaller beta0 gives a larger stable region ({configurations} at {v0} m/s; the published counts are C9's)"
  where: "§3.3"
  kind: smaller_beta0_larger_region
  protocol: *paper_protocol
  v0: 36
  configurations: [jcurve-115, jcurve-165]
  published: true
  rounding: 0
  reason: "a yes/no statement on two counts"
Q7:
  claim: "Fig. 7a (E = {map.energy} J, alpha0 = {map.alpha0} deg, k~ = {map.k_tilde}): fixed points exist for beta0 {map.beta0} deg; smaller beta0 gives a higher fixed point"
  where: "§3.4, Fig. 7a"
  kind: returnmap_fixed_points
  returnmap: fig7a
  # the map its published value was read on, as far as the paper gives it (config
  # returnmaps computes it): the curves' dimension (by; alpha0 for Fig. 8) holds the
  # values named here and may hold more, every other coordinate is this
  spec: {model: jcurve, beta0: [115, 140, 165], k_tilde: 18.75, alpha0: [50], energy: 34424.8}
  by: beta0
  published: true
  rounding: 0
  reason: "a yes/no statement on fixed points located to 1e-12 m"
Q8:
  claim: "Fig. 7b (alpha0 = {map.alpha0} deg, k~ = {map.k_tilde}, beta0 = {map.beta0} deg): fixed points at several speeds (here {map.v0} m/s); lower speed gives a higher fixed point"
  where: "§3.4, Fig. 7b"
  kind: returnmap_fixed_points
  returnmap: fig7b
  spec: {model: jcurve, beta0: [115], k_tilde: 23.8, alpha0: [47], v0: [29, 31]}  # 29, 31 named
  by: v0
  explorations: [fig7b-bound-0.35]
  published: true
  rounding: 0
  reason: "a yes/no statement on fixed points located to 1e-12 m"
Q9:
  claim: "Fig. 8 (v0 = {map.v0} m/s, k~ = {map.k_tilde}, beta0 = {map.beta0} deg, alpha0 = {map.alpha0} deg): the fixed point and y_i+1 fall as alpha0 rises"
  where: "§4, Fig. 8"
  kind: returnmap_alpha0_order
  returnmap: fig8
  spec: {model: jcurve, beta0: [115], k_tilde: 40, v0: [29]}  # "several alpha0"
  explorations: [fig8-alpha0-50-58]
  published: true
  rounding: 0
  reason: "a yes/no statement on fixed points located to 1e-12 m"
