$schema: "https://json-schema.org/draft/2020-12/schema"
description: Configuration of the replication study (config/config.yaml).
type: object
additionalProperties: false
required: [configurations, speeds, speeds_per_job, grid, max_steps, y0, max_compression,
           integrator, returnmaps, returnmap_points, returnmap_span, figures,
           claims_registry]
$defs:
  model:
    description: "leg model: the paper's three, or segmented (a two-segment leg whose knee spring is given as data, `spring`)"
    enum: [slip, constant, jcurve, segmented]
  spring:
    description: "a spring curve as data: normalised (elongation, force) points from [0, 0] through [1, 1] (x: elongation over that at 30 % compression; y: force over the force at x = 1) and their interpolation; the knee spring of model segmented, or the leg spring of model slip"
    type: object
    additionalProperties: false
    required: [points]
    properties:
      points:
        type: array
        minItems: 2
        items: {type: array, minItems: 2, maxItems: 2, items: {type: number}}
      interpolation: {enum: [polynomial, pchip], default: polynomial}
  beta0:
    description: nominal knee angle beta0 [deg], in (0, 180)
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 180
  fraction:
    description: compression dl/l0 [1], in (0, 1)
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
  speed:
    description: horizontal speed at the first apex v0 [m/s], > 0
    type: number
    exclusiveMinimum: 0
  speeds:
    description: first-apex speeds v0 [m/s] from start to stop (included) in steps of step
    type: object
    additionalProperties: false
    required: [start, stop, step]
    properties:
      start: {$ref: "#/$defs/speed"}
      stop: {$ref: "#/$defs/speed"}
      step: {$ref: "#/$defs/speed"}
  integrator:
    description: stance integrator (DOP853) tolerances
    type: object
    additionalProperties: false
    required: [rtol, atol]
    properties:
      rtol: {description: "relative tolerance [1], in (0, 1)", type: number,
             exclusiveMinimum: 0, exclusiveMaximum: 1}
      atol: {description: "absolute tolerance [m, m/s], in (0, 1)", type: number,
             exclusiveMinimum: 0, exclusiveMaximum: 1}
  reading_max_compression:
    description: "fall bounds on dl/l0 [1] in (0, 1), or none (no bound)"
    type: array
    minItems: 1
    uniqueItems: true
    items: {anyOf: [{$ref: "#/$defs/fraction"}, {const: none}]}
  reading_stability:
    description: "criteria for a cell that survived max_steps: name -> rule survive | period1 (|y_N - y_N-1| <= tol [m]) | period12 (or |y_N - y_N-2| <= tol)"
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[a-z0-9][a-z0-9.+-]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [rule]
      properties:
        rule: {enum: [survive, period1, period12]}
        tol: {description: "apex-height tolerance [m]", type: number, exclusiveMinimum: 0}
  reading_integrator:
    description: "stance integrators: name -> method dop853 | dp54 (ode45's Dormand-Prince 5(4); rtol/atol are RelTol/AbsTol) with rtol, atol; or rk4 with its fixed step dt [s]"
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[a-z0-9][a-z0-9.+-]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [method]
      properties:
        method: {enum: [dop853, dp54, rk4]}
        rtol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        atol: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
        dt: {description: "fixed step [s]", type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
  reading_g:
    description: "gravity [m/s^2]"
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: number, exclusiveMinimum: 0}
properties:
  configurations:
    description: the sweeps, name -> leg; names are used in paths and in the claims registry
    type: object
    minProperties: 1
    propertyNames: {pattern: "^[a-z][a-z0-9-]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [model]
      properties:
        model: {$ref: "#/$defs/model"}
        beta0: {$ref: "#/$defs/beta0"}
        spring: {$ref: "#/$defs/spring"}
        max_compression: {$ref: "#/$defs/fraction",
                          description: "fall bound on dl/l0 for this configuration [1], in (0, 1)"}
  speeds: {$ref: "#/$defs/speeds"}
  speeds_per_job:
    description: "number of speeds one sweep job of the study's configurations computes [1], >= 1 (a design point's sweep is one job of all its speeds)"
    type: integer
    minimum: 1
  configurations_per_job:
    description: "number of configurations one sweep job computes, one after another [1], >= 1 (default 1; on a cluster, fewer and larger jobs: profiles/slurm)"
    type: integer
    minimum: 1
  grid:
    description: the (k_tilde x alpha0) grid of every steps-to-fall map
    type: object
    additionalProperties: false
    required: [k_min, k_max, n_k, alpha_min, alpha_max, n_alpha]
    properties:
      k_min: {description: "lowest dimensionless stiffness k_tilde [1], >= 0", type: number, minimum: 0}
      k_max: {description: "highest k_tilde [1], > k_min", type: number, exclusiveMinimum: 0}
      n_k: {description: "number of k_tilde values [1], >= 2", type: integer, minimum: 2}
      alpha_min: {description: "lowest angle of attack alpha0 [deg], in (0, 90]", type: number,
                  exclusiveMinimum: 0, maximum: 90}
      alpha_max: {description: "highest alpha0 [deg], in (alpha_min, 90]", type: number,
                  exclusiveMinimum: 0, maximum: 90}
      n_alpha: {description: "number of alpha0 values [1], >= 2", type: integer, minimum: 2}
  max_steps:
    description: "steps counted before a cell is called stable [1], in [1, 32767] (the stored steps are int16: springlegs.simulate.MAX_STEPS_LIMIT)"
    type: integer
    minimum: 1
    maximum: 32767
  y0:
    description: first apex height [m], > 0
    type: number
    exclusiveMinimum: 0
  max_compression: {$ref: "#/$defs/fraction",
                    description: "fall bound on the virtual-leg compression dl/l0 [1], in (0, 1)"}
  integrator: {$ref: "#/$defs/integrator"}
  returnmaps:
    description: apex return maps, name -> parameters (one curve per beta0 x alpha0 x speed)
    type: object
    propertyNames: {pattern: "^[a-z0-9][a-z0-9.-]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [model, k_tilde, alpha0]
      oneOf: [{required: [energy]}, {required: [v0]}]
      properties:
        model: {$ref: "#/$defs/model"}
        beta0: {description: "nominal knee angles [deg] (two-segment legs; none for slip)",
                type: array, minItems: 1, uniqueItems: true, items: {$ref: "#/$defs/beta0"}}
        k_tilde: {description: "dimensionless reference stiffness [1], >= 0", type: number,
                  minimum: 0}
        alpha0: {description: "angles of attack [deg], in (0, 90]", type: array, minItems: 1,
                 uniqueItems: true, items: {type: number, exclusiveMinimum: 0, maximum: 90}}
        energy: {description: "total energy E [J], > 0", type: number, exclusiveMinimum: 0}
        v0: {description: "speeds at a 1 m apex that fix E [m/s]", type: array, minItems: 1,
             uniqueItems: true, items: {$ref: "#/$defs/speed"}}
        max_compression: {$ref: "#/$defs/fraction",
                          description: "fall bound on dl/l0 for this map [1], in (0, 1)"}
        spring: {$ref: "#/$defs/spring"}
  returnmap_points:
    description: number of apex heights on each return map [1], >= 3
    type: integer
    minimum: 3
  returnmap_span:
    description: apex heights from y_td to y_td + span*l0 [l0], > 0
    type: number
    exclusiveMinimum: 0
  design:
    description: "the design map (`snakemake -j2 design`): the study's metrics of each knee spring over a range of knee angles"
    type: object
    additionalProperties: false
    required: [beta0, legs, k_tilde, v0]
    properties:
      beta0:
        description: knee angles [deg] from start to stop (included) in steps of step
        type: object
        additionalProperties: false
        required: [start, stop, step]
        properties:
          start: {$ref: "#/$defs/beta0"}
          stop: {$ref: "#/$defs/beta0"}
          step: {type: number, exclusiveMinimum: 0}
      legs: {description: "knee springs mapped: constant, jcurve, or configurations of model segmented",
             type: array, minItems: 1, uniqueItems: true, items: {type: string}}
      k_tilde: {description: "the stiffness row [1] whose stable speed range the map gives", type: number, minimum: 0}
      v0: {description: "the speed [m/s] of the map's stable cells, alpha widths and minimum k_tilde", type: number, exclusiveMinimum: 0}
  optimize:
    description: "the spring search (`snakemake -j2 optimize`): a seeded multi-objective Optuna search over monotone springs (pchip through (0, 0), interior_x and (1, 1)) and, for the knee family, beta0"
    type: object
    additionalProperties: false
    required: [family, interior_x, objectives, k_tilde, v0, trials, workers, seed, startup_trials]
    properties:
      family: {description: "knee: the knee spring of model segmented and beta0; leg: the leg spring of slip", enum: [knee, leg]}
      interior_x:
        description: "x of the spring's interior points, increasing, strictly inside (0, 1); their y are searched"
        type: array
        minItems: 1
        items: {type: number}
      beta0:
        description: "knee angles [deg] searched (family knee): low to high, in steps of step if given"
        type: object
        additionalProperties: false
        required: [low, high]
        properties:
          low: {type: number}
          high: {type: number}
          step: {type: number, exclusiveMinimum: 0}
      objectives:
        description: "what is maximised: speed_range (in the row k_tilde), highest_speed, stable_cells (at v0)"
        type: array
        minItems: 1
        items: {type: string}
      k_tilde: {description: "the stiffness row [1] of the speed range (a node of the grid; any value when speed_range is no objective)", type: number, minimum: 0}
      speeds:
        description: "the speeds [m/s] every leg of the search is swept on (as key speeds); null or absent: the study's speeds. A wider top sees past the study's (a design stable at the new top is still a lower bound), at a cost about proportional to the speeds above each design's highest"
        anyOf: [{$ref: "#/$defs/speeds"}, {type: "null"}]
      v0: {description: "the speed [m/s] of the stable cells (one of the search's speeds)", type: number, exclusiveMinimum: 0}
      trials: {description: "trials in all (a rerun with more continues the search)", type: integer}
      workers: {description: "Snakemake jobs a round, running trials against the one storage (2 threads each)", type: integer}
      round_size: {description: "trials a round (default 50): a trial is drawn from every trial of the rounds before and its worker's own earlier ones, so the search is the same for any timing; with one worker, from every trial before it, whatever the round", type: integer}
      seed: {description: "seed of the sampler (TPE)", type: integer}
      startup_trials: {description: "random trials before TPE models the front", type: integer, minimum: 0}
      storage: {description: "an Optuna storage: null (sqlite:///results/optimize/search.db), a database URL, or journal:PATH (a JournalStorage file, e.g. on a cluster's shared filesystem)", type: [string, "null"]}
  readings:
    description: "the readings study (`snakemake -j2 readings`): the claims under other readings of the methods, one knob at a time around today's (the study's own: its max_compression, integrator and grid, g = 9.81, rule survive; added to the values when missing) and in the factorial of the knobs that move a claim"
    type: object
    additionalProperties: false
    required: [max_compression, stability, integrator, g, grid, factorial_exclude, chunks]
    properties:
      max_compression: {$ref: "#/$defs/reading_max_compression"}
      stability: {$ref: "#/$defs/reading_stability"}
      integrator: {$ref: "#/$defs/reading_integrator"}
      g: {$ref: "#/$defs/reading_g"}
      grid:
        description: "grid resolutions: n x n cells over the study's k_tilde and alpha0 ranges"
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 2, maximum: 1024}
      factorial_exclude:
        description: "knobs varied one at a time only (grid: the resolution study)"
        type: array
        uniqueItems: true
        items: {enum: [max_compression, stability, integrator, g, grid]}
      chunks: {description: "jobs the factorial readings are split into; 0: the one-at-a-time set only", type: integer, minimum: 0, maximum: 64}
      noise:
        description: "readings within numerical noise of today's, one knob at a time (as the knobs above; no grid): each quantitative claim's tolerance is its rounding plus the largest change they make (check_claims)"
        type: object
        additionalProperties: false
        minProperties: 1
        properties:
          max_compression: {$ref: "#/$defs/reading_max_compression"}
          stability: {$ref: "#/$defs/reading_stability"}
          integrator: {$ref: "#/$defs/reading_integrator"}
          g: {$ref: "#/$defs/reading_g"}
      explain:
        description: "other readings the default run tries, one knob at a time (as the knobs above; no grid): a deviation's finding names those that reproduce it, or the closest (never a tolerance)"
        type: object
        additionalProperties: false
        minProperties: 1
        properties:
          max_compression: {$ref: "#/$defs/reading_max_compression"}
          stability: {$ref: "#/$defs/reading_stability"}
          integrator: {$ref: "#/$defs/reading_integrator"}
          g: {$ref: "#/$defs/reading_g"}
  figures:
    description: what the figures show beyond the configurations (all of which they draw)
    type: object
    additionalProperties: false
    required: [fig4_beta0, fig6_speeds]
    properties:
      fig4_beta0: {description: "knee angles [deg] of Fig. 4's force curves (and of the forces a claim reads: the registry's force_ordering claims need theirs among them)", type: array,
                   minItems: 1, uniqueItems: true, items: {$ref: "#/$defs/beta0"}}
      fig6_speeds: {description: "speeds [m/s] of Fig. 6's maps, one column each (a speed not swept is marked so)",
                    type: array, minItems: 1, uniqueItems: true, items: {$ref: "#/$defs/speed"}}
  claims_registry:
    description: "path of the registry of published claims (YAML), relative to the repository; null: a study with no claims (its sweeps, metrics, return maps and figures; no checks, replication report or readings study)"
    type: [string, "null"]
    minLength: 1
