# The paper's whole study (docs/methods.md §2-3); the default of `snakemake -j2`.
# Every key is described, with units, in workflow/schemas/config.schema.yaml.

configurations:            # one steps-to-fall sweep each: name -> leg
  slip:         {model: slip}
  constant-115: {model: constant, beta0: 115}
  constant-165: {model: constant, beta0: 165}
  jcurve-115:   {model: jcurve, beta0: 115}
  jcurve-165:   {model: jcurve, beta0: 165}

# v0 [m/s], whole m/s, stop included: below the paper's lowest stable speed (5 m/s) and
# above its highest (92 m/s), so that both are results the sweep can refute (C4, C5)
speeds: {start: 1, stop: 100, step: 1}
speeds_per_job: 50                      # speeds one sweep job computes (interleaved; a design point: all)
configurations_per_job: 1               # configurations one sweep job computes (profiles/slurm: 5)

grid:                                   # docs/methods.md §3: 64 x 64
  k_min: 0
  k_max: 50
  n_k: 64
  alpha_min: 30
  alpha_max: 90
  n_alpha: 64

max_steps: 50                           # steps counted; 50 = stable (§2.3)
y0: 1.0                                 # first apex height [m]
max_compression: 0.3                    # fall bound on dl/l0 (docs/methods.md §2, reading of §2.2.2)
integrator: {rtol: 1.0e-11, atol: 1.0e-12}

# Return maps of Fig. 7 and 8 (§3.4, §4): parameters as the paper gives them.
returnmaps:
  fig7a: {model: jcurve, beta0: [115, 140, 165], k_tilde: 18.75, alpha0: [50], energy: 34424.8}
  fig7b: {model: jcurve, beta0: [115], k_tilde: 23.8, alpha0: [47], v0: [25, 27, 29, 31]}
  # Fig. 8's angles of attack are the study's: the paper's text names none ("at different alpha0")
  fig8:  {model: jcurve, beta0: [115], k_tilde: 40, alpha0: [44, 46, 48, 50, 52], v0: [29]}
  # exploration of the Q8 deviation: the same map with the compression bound lifted
  fig7b-bound-0.35: {model: jcurve, beta0: [115], k_tilde: 23.8, alpha0: [47],
                     v0: [25, 27, 29, 31], max_compression: 0.35}
  # exploration of the Q9 deviation: Fig. 8's map at steeper angles of attack, as far as
  # 2-deg steps from 50 deg hold a fixed point with |s| < 1 (the report gives each)
  fig8-alpha0-50-58: {model: jcurve, beta0: [115], k_tilde: 40, alpha0: [50, 52, 54, 56, 58],
                      v0: [29]}
returnmap_points: 600                   # apex heights on each map
returnmap_span: 1.5                     # y from y_td to y_td + span*l0 [m]

# The design map (`snakemake -j2 design`; README "What the pipeline does"): each knee spring's metrics
# over knee angles the paper did not sample. Points equal to a configuration reuse its sweep.
design:
  beta0: {start: 100, stop: 175, step: 5}   # knee angles [deg]
  legs: [constant, jcurve]                  # knee springs: models, or configurations of model segmented
  k_tilde: 41.2698                          # stiffness row of the speed range (as C1-C3)
  v0: 29                                    # speed of stable cells, alpha widths, minimum k~ (as C6, C8, C10)

# What the figures show beyond the configurations (each configuration is drawn in
# every figure, styled by its model and beta0)
figures:
  fig4_beta0: [115, 140, 165]           # knee angles [deg] of the force curves (Fig. 4)
  fig6_speeds: [7, 29, 36]              # speeds [m/s] of the steps-to-fall maps (Fig. 6)

claims_registry: paper_checks/claims.yaml  # null: a study that checks no claims (README)

# The spring search (`snakemake -j2 optimize`; docs/methods.md §9): of all monotone knee
# springs (pchip through (0, 0), points at interior_x, (1, 1)) and knee angles, which run
# best by the paper's own measures, on the study's grid and speeds.
optimize:
  family: knee                          # knee: model segmented's knee spring and beta0; leg: slip's leg spring
  interior_x: [0.2, 0.4, 0.6, 0.8]      # x of the searched points (their y are the parameters)
  beta0: {low: 100, high: 175, step: 1} # knee angles [deg]
  objectives: [speed_range, highest_speed, stable_cells]  # each maximised
  speeds: null                          # the search's sweep [m/s] as key speeds; null: the study's
  k_tilde: 41.2698                      # row of the speed range (as C1-C3)
  v0: 29                                # speed of the stable cells (as C6)
  trials: 200                           # in all: a rerun with more continues the search
  workers: 1                            # Snakemake jobs a round, 2 threads each, one storage
  round_size: 50                        # trials a round: each is drawn from the rounds before
                                        # and its worker's own (docs/methods.md §9)
  seed: 2026
  startup_trials: 20                    # random trials before TPE
  storage: null                         # null: sqlite:///results/optimize/search.db; a URL; journal:PATH

# The readings study (`snakemake -j2 readings`; docs/methods.md §8): every claim recomputed
# under other plausible readings of the methods. A reading is one value per knob; the
# design is the one-at-a-time set around today's reading (the study's own, taken from the
# keys above: max_compression, integrator, grid, g = 9.81, "survive"; it stays the default)
# plus the full factorial of the knobs that move a claim one at a time.
readings:
  max_compression: [0.29, 0.295, 0.297, 0.3, 0.303, 0.305, 0.31, none]  # fall bound on dl/l0; none: no bound
  stability:                              # when a cell that survived max_steps counts as stable
    survive: {rule: survive}
    period1-1mm: {rule: period1, tol: 1.0e-3}     # and |y_N - y_N-1| <= tol [m]
    period1-1um: {rule: period1, tol: 1.0e-6}
    period12-1mm: {rule: period12, tol: 1.0e-3}   # or a period-2 orbit, |y_N - y_N-2| <= tol
  integrator:                             # the stance integrator (docs/methods.md §8)
    dop853: {method: dop853, rtol: 1.0e-11, atol: 1.0e-12}
    ode45: {method: dp54, rtol: 1.0e-3, atol: 1.0e-6}        # MATLAB's defaults
    ode45-rtol1e-6: {method: dp54, rtol: 1.0e-6, atol: 1.0e-6}
    rk4-1ms: {method: rk4, dt: 1.0e-3}
    rk4-0.1ms: {method: rk4, dt: 1.0e-4}
  g: [9.81, 9.8]                          # gravity [m/s^2]
  grid: [64, 127, 253]                    # n x n cells over the study's k_tilde and alpha0 ranges;
                                          # 63r+1 points refine the 64-point grid, keeping its nodes
  factorial_exclude: [grid]               # the grid is the resolution study: one at a time
  chunks: 4                               # jobs the factorial is split into
  # The readings the default run (`snakemake -j2`) computes for check_claims, one knob at a
  # time around today's, in the knobs' terms above; each recomputes the quantitative claims
  # on the speeds that decide them.
  noise:                                  # within numerical noise: each claim's tolerance
    max_compression: [0.299999, 0.300001]
    integrator:
      dop853-rtol1e-9: {method: dop853, rtol: 1.0e-9, atol: 1.0e-10}
  explain:                                # other readings a deviation's finding tries
    max_compression: [0.31, none]
    integrator:
      dop853-rtol1e-6: {method: dop853, rtol: 1.0e-6, atol: 1.0e-8}
