$schema: "http://json-schema.org/draft-07/schema#"
title: scene
description: >
  One case of the workbench: a size mixture on a periodic inclined chute. Units: lengths in
  smallest diameters d_s, time in sqrt(d_s/g), stress in rho_p g d_s. This file is the single
  definition of a scene; the workflow, the continuum solver and the deck generator all read
  scenes through the `scene` package, which fills these defaults.
type: object
additionalProperties: false
required: [name, species]
allOf:
  - if:
      properties: {kind: {const: shear}}
      required: [kind]
    then: {required: [shear, dem]}
    else: {required: [theta]}
  - if:
      properties: {kind: {enum: [alpha_map, shear]}}
      required: [kind]
    then: {}
    else: {required: [depth, t_end]}
properties:
  kind:
    type: string
    enum: [chute, alpha_map, shear]
    default: chute
    description: >
      chute: a transient periodic-chute case; alpha_map: only the alpha(f) map of the mixture (no solve);
      shear: a DEM plane-shear cell at imposed normal pressure (the `shear` fields; no theta, depth or
      t_end: the run's length follows from shear.strain), for the rheology calibration

  shear:
    description: "the plane-shear cell of a `kind: shear` scene (null for every other kind)"
    default: null
    oneOf:
      - {type: "null"}
      - type: object
        additionalProperties: false
        properties:
          boundaries:
            type: string
            enum: [walls, lees-edwards]
            default: walls
            description: >
              walls: between two rough walls of frozen spheres, the top one under the load and moved at
              V (the flow may localise in a thin cell); lees-edwards: periodic in all three directions,
              sheared homogeneously by the box's tilt (fix deform, remapped velocities) at gammadot =
              V / gap, the normal stress sigma_yy held at P by a barostat on the box height (fix
              nph/sphere): mu, I and phi from the global stress, no walls, no bins
          pressure:
            type: number
            default: 10.0
            description: >
              normal load P on the top wall per unit area, rho_p g d_s (the calibration chutes' bulk
              holds 1-6); with k_n = 2e5 m_s g/d_s the contacts stay as stiff as there (k_n / (P d) ~ 1e4)
          gap:
            type: number
            default: 10.0
            description: >
              nominal gap between the wall surfaces, d_s: the flowing solid volume is gap x phi_max x Lx x Lz
              (phi_max of the scene's parameter set), so the gap under load dilates with I (lees-edwards:
              the box height at phi_max)
          box:
            type: array
            items: {type: number}
            minItems: 2
            maxItems: 2
            default: [6, 6]
            description: "[Lx, Lz], periodic, d_s (at least 4 largest diameters each)"
          inertial_number:
            type: [number, "null"]
            default: null
            description: >
              target I: the top wall moves at V = I sqrt(P/rho_p) gap / d_mix (d_mix the volume-weighted mean
              diameter); the measured bulk I differs by the wall slip and the dilation. Give this or wall_velocity
          wall_velocity:
            type: [number, "null"]
            default: null
            description: "imposed velocity of the top wall in x, sqrt(g d_s) (instead of inertial_number)"
          strain:
            type: number
            default: 2.0
            description: "shear strain V t / gap of the sheared stage; its duration t_end = strain gap / V (at least t_min)"
          t_min:
            type: number
            default: 20.0
            description: "shortest sheared stage, sqrt(d_s/g) (high I: many strains are cheap)"
          t_max:
            type: number
            default: 2000.0
            description: "longest sheared stage allowed (a lower I is refused: it would cost too much)"
          t_compress:
            type: number
            default: 5.0
            description: "the load compresses the loose lattice this long before the shear starts"
          frames:
            type: integer
            default: 40
            description: "particle frames over the sheared stage (dump interval t_end / frames; dem.sampling.dump_interval is not used)"
          walls:
            description: "the two rough walls: a monolayer of frozen spheres each (null: refused, a shear cell needs both)"
            default: {}
            oneOf:
              - {type: "null"}
              - type: object
                additionalProperties: false
                properties:
                  d: {type: number, default: 1.0, description: "diameter of the wall spheres, d_s"}
                  roughness: {type: number, default: 0.5, description: "height jitter of the wall spheres, in wall diameters (0: flat lattice)"}

  name:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9._+-]*$"
    description: case id; used as the results folder name
  figure:
    type: string
    default: ""
    description: paper scene (figure id) this case belongs to
  description:
    type: string
    default: ""
  species:
    type: array
    minItems: 1
    description: any number of species, any order
    items:
      type: object
      additionalProperties: false
      required: [name, d, fraction]
      properties:
        name: {type: string, pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
        d: {type: number, description: "diameter in d_s"}
        fraction: {type: number, description: "overall volume fraction f_i^T"}
  theta:
    type: number
    description: inclination in degrees
  init:
    description: "mixed | snb | lnb | {table: CSV with columns y (or xi) and f_<species>, time, inventory}"
    default: mixed
    oneOf:
      - {type: string, enum: [mixed, snb, lnb]}
      - type: object
        additionalProperties: false
        required: [table]
        properties:
          table: {type: string}
          time: {type: number, default: 0.0, description: "time of the table state; the run starts there (0 <= time < t_end; a table with a t column must hold this time, whose rows are used)"}
          inventory:
            type: string
            enum: [refuse, renormalise]
            default: refuse
            description: >
              the table's inventory (int f_i dxi) must hold the scene's fractions within 2 % (refuse);
              renormalise: rescale the table to them (every cell still sums to 1), and say so
          velocity: {type: boolean, default: true, description: "take v from the table when it has a v column"}
  depth:
    type: number
    description: "h_min, depth of the layer at rest (phi = phi_max), in d_s"
  t_end:
    type: number
  output:
    type: object
    default: {}
    additionalProperties: false
    properties:
      profile_times:
        type: array
        items: {type: number}
        default: []
        description: "times of profiles.csv rows; empty: 0, and t_end/5 steps"
      timeseries_dt:
        type: number
        default: 0
        description: "interval of timeseries.csv rows; 0: t_end/500"
  model:
    type: object
    default: {}
    additionalProperties: false
    description: model settings and overrides of any model parameter
    properties:
      parameter_set:
        type: string
        default: calibrated
        description: "name of a set in scene/parameters/ or a path to a YAML parameter set"
      mu_s: {type: number}
      mu_m: {type: number}
      I0: {type: number}
      phi_max: {type: number}
      beta: {type: number}
      a: {type: number}
      c: {type: number}
      b: {type: number}
      lambda1: {type: number}
      lambda2: {type: number}
      R1: {type: number}
      R2: {type: number}
      chi_phi: {type: number, description: "composition dependence of phi_max (used only with phi_composition)"}
      phi_composition:
        type: boolean
        default: false
        description: >
          beyond the paper (its conclusion asks for it): phi_max depends on the local composition,
          phi_max(f) = phi_max + chi_phi sum_{d_i > d_j} f_i f_j (1 - d_j/d_i), chi_phi fitted from the
          DEM mixtures (calibration); false: one phi_max for every composition, as in the paper
      phi_min:
        type: number
        default: 0.45
        description: "lower bound of phi = phi_max - beta I, reached in the top cells where I is large; in a fast flow the whole layer can reach it, and h = depth phi_max/phi_min then follows this bound (docs/model.md, open point 7)"
      dilatancy:
        type: boolean
        default: true
        description: "false: phi = phi_fixed everywhere and h = depth"
      phi_fixed:
        type: [number, "null"]
        default: null
        description: "solids fraction when dilatancy is off (null: phi_max)"
      velocity:
        type: string
        enum: [solve, steady, given]
        default: solve
        description: "solve: momentum balance from rest; steady: prescribed quasi-steady mu(I) profile, no momentum solve; given: the flow (v, phi, h in time) read from model.given_flow, no momentum solve (segregation given a flow, e.g. the DEM's)"
      given_flow:
        type: [string, "null"]
        default: null
        description: "with velocity: given (and only then), a CSV path (relative to the scene file) with columns t, y, phi, v, h: one block of rows per time, y the bin centres in d_s, h the layer height of that time; rows with an empty phi or v are left out; its times must span [init.time, t_end] (the layout of results/<case>/dem/flow.csv; scene/given_flow.py)"
      lift:
        type: object
        default: {}
        additionalProperties: false
        properties:
          enabled: {type: boolean, default: false}
          A: {type: [number, "null"], default: null}
          B: {type: [number, "null"], default: null}
      evolve:
        type: [array, "null"]
        items: {type: string}
        default: null
        description: "species whose equations are solved (N-1 of them); the one left out is 1 - sum. null: all N with pairwise fluxes"
      segregation_force:
        type: string
        enum: [yennemadi]
        default: yennemadi
        description: "dilute-limit segregation force alpha0(r, phi) (continuum.closures.DILUTE_FORCES: another model is one function there plus its name here)"
      same_size_is_one_material:
        type: boolean
        default: true
        description: "species of equal diameter share alpha0 = 0 and the group concentration (docs/model.md, open point 2); false: each species' own concentration, the literal reading of the paper"
      shear_rate_regularisation:
        type: number
        default: 1.0e-5
        description: "tau = mu P gdot / sqrt(gdot^2 + eps^2); eps in 1/time"
      allow_accelerating:
        type: boolean
        default: false
        description: "run outside the steady-flow window (accelerating flow) to t_end"
      numerics:
        type: object
        default: {}
        additionalProperties: false
        properties:
          cells: {type: integer, default: 224, description: "finite volumes across the layer; a scene file sets more (or face_order 4) where the default misses the 5e-4 d_s aim in y_com: how each file's numerics were chosen and the errors they reach are in docs/accuracy.md (benchmarks/continuum_grid.py, results/accuracy/continuum)"}
          surface_refinement: {type: number, default: 2.0, description: "ratio of largest to smallest cell (cells shrink towards the surface and base)"}
          rtol: {type: number, default: 1.0e-4, description: "relative tolerance of the time integration (scipy's BDF) (at the default the time error stays below the space error on the 25 deg scenes: docs/accuracy.md)"}
          atol: {type: number, default: 1.0e-7}
          max_step: {type: number, default: 0, description: "longest time step, in sqrt(d_s/g); 0: no limit"}
          face_order: {type: integer, enum: [2, 4], default: 2, description: "species face exchanges: 2 Scharfetter-Gummel; 4 blended towards fourth-order central exchanges in the bulk (SG at large cell Peclet numbers and next to empty cells), a five-cell stencil: it pays where the transport at a sharp interface dominates, the large-near-base starts (their files set it), at a higher cost per step; the well-mixed scenes stay second order overall (the fields are). docs/accuracy.md"}
          dilatancy_jacobian: {type: string, enum: [frozen, exact], default: frozen, description: "Newton matrix of scipy's BDF for a dilatant layer: frozen holds the depth h and the pressure P of the state (the banded Jacobian, a band LU); exact adds their coupling to phi (the overburden per face as auxiliary unknowns and h as a border, still banded: continuum.newton, one band LU of about 1.5x the unknowns); pays where the frozen one converges slowly, a fast flow whose whole layer crosses the phi_min floor: tern-1.5-30 1441 RHS evaluations and 1.4 s against 7025 and 9 s frozen, the same error (2026-12-23)"}
  dem:
    description: "DEM set-up; absent (null) for a model-only scene"
    default: null
    oneOf:
      - {type: "null"}
      - type: object
        additionalProperties: false
        properties:
          base:
            type: array
            items: {type: number}
            minItems: 2
            maxItems: 2
            default: [20, 20]
            description: "paper-size base [Lx, Lz] in d_s"
          seeds:
            type: array
            items: {type: integer}
            minItems: 1
            default: [1]
          restart_model_at:
            oneOf: [{type: number}, {const: well_mixed}, {type: "null"}]
            default: null
            description: >
              also run the model restarted from the binned DEM state at this time (paper fig. 10), or
              'well_mixed': at the DEM's own well-mixed point, where the species' centres of mass are
              closest (the paper's t = 1000 for its large-near-base start at 28 d_s)
          start_shear:
            type: number
            minimum: 0
            default: 0.0
            description: >
              downhill velocity of the surface (sqrt(g d_s)) given to the settled layer at the tilt,
              a linear profile from zero at the base; 0 starts from rest as the paper does
          small:
            type: object
            default: {}
            additionalProperties: false
            description: "small-scale variant: keeps sizes, fractions, angle, arrangement"
            properties:
              base: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [8, 8]}
              depth: {type: number, default: 15}
              t_end: {type: number, default: 400}
              seeds: {type: array, items: {type: integer}, minItems: 1, default: [1]}
              restart_model_at: {oneOf: [{type: number}, {const: well_mixed}, {type: "null"}], default: null}
              mpi_ranks: {type: integer, default: 1, description: "small boxes run one rank each, several at once"}
              skip:
                type: [string, "null"]
                default: null
                description: "why this scene has no small-scale DEM (it then runs DEM at paper size only; the model still runs)"
              start_shear:
                type: number
                minimum: 0
                default: 1.0
                description: >
                  as dem.start_shear: the settled mixtures of 2:1 and 3:1 size ratios in these thin
                  layers sit below their start threshold at 25 deg (a settled packing needs a steeper
                  angle to start than a flowing one to stop) and creep for hundreds of time units;
                  the model's mu(I) has no such hysteresis, so the small layer is set shearing
          contact:
            type: object
            default: {}
            additionalProperties: false
            properties:
              kn: {type: number, default: 2.0e+5, description: "normal stiffness in m_s g / d_s"}
              kt_over_kn: {type: number, default: 0.2857142857142857}
              friction: {type: number, default: 0.5}
              restitution: {type: number, default: 0.88}
              collision_steps: {type: number, default: 50, description: "time step = shortest pair collision time / this"}
          base_roughness:
            type: object
            default: {}
            additionalProperties: false
            properties:
              d:
                oneOf: [{type: number}, {const: largest}]
                default: largest
                description: "diameter of the frozen base particles, d_s, or 'largest': the largest species' (the default: with two layers it keeps every core scene's slip within 3 % of the surface velocity, docs/dem.md)"
              layers: {type: number, default: 2.0, description: "thickness of the kept base layer in base diameters"}
          sampling:
            type: object
            default: {}
            additionalProperties: false
            properties:
              dump_interval: {type: number, default: 10.0, description: "time between particle dumps"}
              restart_interval: {type: number, default: 50.0}
              thermo_interval: {type: number, default: 1.0}
              bin_width: {type: number, default: 0.5, description: "profile bin width in d_s"}
              average_window: {type: number, default: 20.0, description: "time window of averaged profiles"}
              stress:
                type: boolean
                default: false
                description: "also dump the per-atom contact stress (LAMMPS compute stress/atom, columns c_satom[1..4] = xx yy zz xy) for the calibration; off keeps the dumps lean"
          settle:
            type: object
            default: {}
            additionalProperties: false
            properties:
              max_time: {type: number, default: 120.0, description: "cap on settling at theta = 0 (pour and free settling together); a layer not settled by then stops the run before the tilt (exit 3). 120: the tall 3:1 lattice of tern-3-lnb needs about 30 to come down"}
              ke_per_particle: {type: number, default: 1.0e-4, description: "settled when the mean kinetic energy per flowing sphere is below this (m_s g d_s), at the end of the drag-limited pour and again after free settling; 1e-4 is an rms speed of 0.014 sqrt(g d_s), 1.4 % of the start shear; the linear-spring bed creeps just below it (docs/dem.md)"}
          mpi_ranks:
            type: integer
            default: 0
            description: "MPI ranks of the paper-size run; 0: by size (one rank below about 5000 atoms, else the local cores)"
  cases:
    type: object
    description: "several cases in one file: key -> overrides of the fields above; case name = name-key"
    additionalProperties: {type: object}

  # -- fields of a scene FILE (they relate its cases; read by scene.read_scene_document, not part of
  #    any one case: a resolved case, results/<case>/scene.yaml, does not carry them)
  overlays:
    type: array
    default: []
    description: >
      model-only consistency checks: pairs of this file's cases (two formulations of one
      mixture) drawn in one panel, y_com(t) of the first as lines and of the second as symbols,
      with the largest |dy_com| (results/figures/<file>/overlays.{png,csv}); empty: none
    items:
      type: object
      additionalProperties: false
      required: [name, cases]
      properties:
        name:
          type: string
          pattern: "^[A-Za-z0-9][A-Za-z0-9._+-]*$"
          description: "the pair's id, <file name>-<name> as a case's (panel title, `pair` column)"
        cases:
          type: array
          items: {type: string}
          minItems: 2
          maxItems: 2
          description: "two case keys of this file's `cases`: [lines, symbols]"
        legend:
          type: array
          items: {type: string}
          minItems: 2
          maxItems: 2
          description: "legend labels of the two; default: the two case keys"
  compare:
    type: object
    default: {}
    additionalProperties: false
    description: "comparisons of this file's DEM cases beyond the DEM-vs-model one every DEM case gets"
    properties:
      phi_composition:
        type: boolean
        default: false
        description: >
          beyond the paper: also run the model with the composition-dependent phi_max
          (model.phi_composition, chi_phi from the calibration) against the DEM of every DEM case of the file
          (results/<case>/compare_phicomp/; only with the calibration on)
