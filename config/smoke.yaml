# A small study that runs the same DAG in seconds (tests). Same keys as config.yaml.
configurations:
  slip:         {model: slip}
  constant-115: {model: constant, beta0: 115}
  constant-165: {model: constant, beta0: 165}
  jcurve-115:   {model: jcurve, beta0: 115}
  jcurve-165:   {model: jcurve, beta0: 165}
speeds: {start: 5, stop: 10, step: 1}
speeds_per_job: 3
configurations_per_job: 1
grid: {k_min: 0, k_max: 50, n_k: 8, alpha_min: 30, alpha_max: 90, n_alpha: 8}
max_steps: 50                # the paper's (§2.3): the claims on stable cells are judged on it alone
y0: 1.0
max_compression: 0.3
integrator: {rtol: 1.0e-10, atol: 1.0e-12}
returnmaps:
  # the paper's maps (Q7-Q9 are judged on them alone: claims.yaml's spec), on 40 apex
  # heights each; Fig. 8 has "several alpha0", here two
  fig7a: {model: jcurve, beta0: [115, 140, 165], k_tilde: 18.75, alpha0: [50], energy: 34424.8}
  fig7b: {model: jcurve, beta0: [115], k_tilde: 23.8, alpha0: [47], v0: [25, 27, 29, 31]}
  fig8:  {model: jcurve, beta0: [115], k_tilde: 40, alpha0: [50, 52], v0: [29]}
  fig7b-bound-0.35: {model: jcurve, beta0: [115], k_tilde: 23.8, alpha0: [47],
                     v0: [25, 27, 29, 31], max_compression: 0.35}
  fig8-alpha0-50-58: {model: jcurve, beta0: [115], k_tilde: 40, alpha0: [50, 52, 54, 56, 58],
                      v0: [29]}
  # a study's own map (a knee spring as data), drawn in a figure of its own
  knee-data: {model: segmented, beta0: [115], k_tilde: 40, alpha0: [50, 54], v0: [29],
              spring: {points: [[0, 0], [0.5, 0.25], [1, 1]], interpolation: pchip}}
returnmap_points: 40
returnmap_span: 1.0
design: {beta0: {start: 115, stop: 165, step: 25}, legs: [jcurve], k_tilde: 42.8571, v0: 7}
readings:
  max_compression: [0.3, 0.31, none]
  stability: {survive: {rule: survive}, period1-1mm: {rule: period1, tol: 1.0e-3}}
  integrator:
    study: {method: dop853, rtol: 1.0e-10, atol: 1.0e-12}
    rk4-1ms: {method: rk4, dt: 1.0e-3}
  g: [9.81, 9.8]
  grid: [8, 12]
  factorial_exclude: []          # the 12-point grid is cheap: in the factorial too
  chunks: 2
  noise: {integrator: {dop853-rtol1e-9: {method: dop853, rtol: 1.0e-9, atol: 1.0e-10}}}
figures: {fig4_beta0: [115, 140, 165], fig6_speeds: [5, 7, 9]}
optimize: {family: knee, interior_x: [0.25, 0.5, 0.75], beta0: {low: 100, high: 175, step: 1},
           objectives: [speed_range, highest_speed, stable_cells], k_tilde: 42.8571, v0: 7,
           trials: 12, workers: 2, round_size: 6, seed: 1,
           startup_trials: 4}
claims_registry: paper_checks/claims.yaml
