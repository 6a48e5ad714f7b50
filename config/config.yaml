# The paper's whole study (docs/methods.md §2-3); the default of `snakemake -j2`.
# Every key is described, with units, in workflow/schemas/config.schema.yaml.

configurations:            # one steps-to-fall sweep each: name -> leg
  slip:         {model: slip}
  constant-115: {model: constant, beta0: 115}
  constant-165: {model: constant, beta0: 165}
  jcurve-115:   {model: jcurve, beta0: 115}
  jcurve-165:   {model: jcurve, beta0: 165}

speeds: {start: 1, stop: 92, step: 1}   # v0 [m/s], whole m/s, stop included
speeds_per_job: 46                      # speeds one sweep job computes (interleaved)

grid:                                   # spec §3: 64 x 64
  k_min: 0
  k_max: 50
  n_k: 64
  alpha_min: 30
  alpha_max: 90
  n_alpha: 64

max_steps: 50                           # steps counted; 50 = stable (§2.3)
y0: 1.0                                 # first apex height [m]
max_compression: 0.3                    # fall bound on dl/l0 (spec §2, reading of §2.2.2)
integrator: {rtol: 1.0e-11, atol: 1.0e-12}

# Return maps of Fig. 7 and 8 (§3.4, §4): parameters as the paper gives them.
returnmaps:
  fig7a: {model: jcurve, beta0: [115, 140, 165], k_tilde: 18.75, alpha0: [50], energy: 34424.8}
  fig7b: {model: jcurve, beta0: [115], k_tilde: 23.8, alpha0: [47], v0: [25, 27, 29, 31]}
  fig8:  {model: jcurve, beta0: [115], k_tilde: 40, alpha0: [44, 46, 48, 50, 52], v0: [29]}
  # exploration of the Q8 deviation: the same map with the compression bound lifted
  fig7b-bound-0.35: {model: jcurve, beta0: [115], k_tilde: 23.8, alpha0: [47],
                     v0: [25, 27, 29, 31], max_compression: 0.35}
returnmap_points: 600                   # apex heights on each map
returnmap_span: 1.5                     # y from y_td to y_td + span*l0 [m]

# Re-computations of the claims with one knob moved. `noise` variants move a knob
# within numerical noise and set each claim's tolerance; `reading` variants try
# other readings of the paper to explain deviations (never used for tolerances).
variants:
  rtol-1e-9:     {kind: noise, integrator: {rtol: 1.0e-9, atol: 1.0e-10}}
  comp-plus:     {kind: noise, max_compression: 0.300001}
  comp-minus:    {kind: noise, max_compression: 0.299999}
  no-comp-bound: {kind: reading, max_compression: 0.95}
  comp-0.31:     {kind: reading, max_compression: 0.31}
  loose-rk:      {kind: reading, integrator: {rtol: 1.0e-6, atol: 1.0e-8}}

# The design map (`snakemake -j2 design`; docs/methods.md §6): each knee spring's metrics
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

claims_registry: paper_checks/claims.yaml
