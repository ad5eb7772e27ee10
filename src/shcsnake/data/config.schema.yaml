# JSON Schema (draft 2020-12) of config/config.yaml; used by snakemake.utils.validate
# and by shcsnake.config. Every key has a type, description (with units), default and bounds.
$schema: https://json-schema.org/draft/2020-12/schema
title: shcsnake configuration
description: Parameters of the paper's Tables 1-3 and experiment sizes. Units SI.
type: object
additionalProperties: false
$defs:
  controller:
    type: object
    additionalProperties: false
    properties:
      id:
        type: integer
        description: >-
          The controller's stable id, unique among the controllers: the controller id
          of its runs' spawn keys (seeds) and its place in every table, plot and
          categorical (by id). The paper's keep theirs (0-6), so reordering or adding
          controllers changes none of their runs
        minimum: 0
        maximum: 4294967295
      label:
        type: string
        description: >-
          Its name in tables and figures (default: the paper's wording, or its key)
        minLength: 1
        maxLength: 60
      family:
        type: string
        description: >-
          Controller family, a name registered in shcsnake.control (serpenoid, shc,
          or one a module of `plugins` registers)
      weights:
        type: string
        enum:
        - lateral_undulation
        - anguilliform
        - learned
        description: SHC weight set
      tactile:
        anyOf:
        - type: boolean
        - const: joint
        description: >-
          Tactile adaptation (+T): true is the paper's, one signal z_T = 1 "if any
          linkage contacts an obstacle" driving every joint (Eq. 7) or every kernel
          (Eq. 18); joint is per joint (beyond the paper, its "alternative SHC
          formulations that allow tactile sensors to impact joints independently",
          §2.2.5): joint i reads the links it joins, i and i+1, the serpenoid keeps one
          amplitude per joint (Eq. 7 per joint, after Travers et al.'s Eq. 6) and the
          SHC one rate per kernel (Eq. 18, kernel k from the joints whose Eq. 12 row
          reads it); false is none
    required:
    - id
    - family
    - tactile
properties:
  seed:
    type: integer
    description: Root seed of every numpy SeedSequence
    default: 1507644
    minimum: 0
    maximum: 9223372036854775807
  plugins:
    type: array
    description: >-
      Modules imported before the config is checked, each registering what it adds
      (a controller family: shcsnake.control.register; an experiment:
      shcsnake.environments.register), in every process that loads the config (the
      workflow and each of its jobs); the one plugin mechanism; optional, none by
      default
    items:
      type: string
      pattern: ^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*$
    maxItems: 20
    uniqueItems: true
  replicates:
    type: integer
    description: >-
      Draws of the uneven channels the claims are judged over (SPEC §11): draw 0 is
      the study's own channels (root seed), draws 1 ... replicates - 1 redraw the
      channels and every uneven-channel noise stream from a seed derived from the
      root. 1 judges on the study's draw alone
    default: 5
    minimum: 1
    maximum: 1000
  robot:
    type: object
    description: Link geometry, tail (1) to head (6) (Table 3)
    additionalProperties: false
    properties:
      half_length:
        type: array
        description: Link half-lengths l_i (m)
        default:
        - 0.09
        - 0.09
        - 0.09
        - 0.09
        - 0.09
        - 0.11
        items:
          type: number
          exclusiveMinimum: 0
          maximum: 1
        minItems: 2
        maxItems: 20
      mass:
        type: array
        description: Link masses m_i (kg)
        default:
        - 0.5
        - 0.5
        - 0.5
        - 0.5
        - 0.5
        - 0.94
        items:
          type: number
          exclusiveMinimum: 0
          maximum: 100
        minItems: 2
        maxItems: 20
      e1:
        type: number
        description: Major radius of the elliptic section (m); robot width 2 e1
        default: 0.09
        maximum: 1
        exclusiveMinimum: 0
      e2:
        type: number
        description: Minor radius of the elliptic section (m)
        default: 0.035
        maximum: 1
        exclusiveMinimum: 0
    required:
    - half_length
    - mass
    - e1
    - e2
  fluid:
    type: object
    description: Fluid parameters (Kelasidi et al. 2017)
    additionalProperties: false
    properties:
      density:
        type: number
        description: Fluid density rho_f (kg/m^3)
        default: 1000.0
        exclusiveMinimum: 0
      C_A:
        type: number
        description: Added mass coefficient
        default: 1.0
        minimum: 0
      C_M:
        type: number
        description: Added inertia coefficient
        default: 1.0
        minimum: 0
      C_f:
        type: number
        description: Drag coefficient along the link axis
        default: 0.03
        minimum: 0
      C_D:
        type: number
        description: Drag coefficient perpendicular to the link
        default: 2.0
        minimum: 0
      added_mass:
        type: boolean
        description: "Include the normal added mass (SPEC \xA72)"
        default: true
      added_mass_form:
        type: string
        enum:
        - kelasidi
        - kirchhoff
        description: >-
          Reading (SPEC §10) of §2.3.1: "Fluid is viscous, incompressible, and irrotational
          in the reference frame of the robot". 'kelasidi' (SPEC §2's first choice):
          Kelasidi's normal added-mass force -mu_n n n^T r'' per link with the added
          inertia -lambda1 theta'', which does not conserve energy. 'kirchhoff' (the
          default, adopted because it conserves energy, docs/fidelity.md §6): the
          potential-flow (Kirchhoff) form that irrotational flow implies, adding per link
          the rotational force terms mu_n omega (u n + v t) and the Munk moment
          -mu_n u v (u, v: the link's velocity along and across its axis), which
          conserves the kinetic energy of body plus fluid.
        default: kirchhoff
    required:
    - density
    - C_A
    - C_M
    - C_f
    - C_D
    - added_mass
    - added_mass_form
  motor:
    type: object
    description: Joint PD motor, Eq. (5)
    additionalProperties: false
    properties:
      k_p:
        type: number
        description: Proportional gain (N m/rad)
        default: 50.0
        minimum: 0
      k_d:
        type: number
        description: Derivative gain (N m s/rad)
        default: 0.5
        minimum: 0
    required:
    - k_p
    - k_d
  sim:
    type: object
    description: Integrator
    additionalProperties: false
    properties:
      dt:
        type: number
        description: >-
          Time step (s); at least 1e-5, a hundredth of the paper's 0.001 (a 60 s
          run is then 6 million steps)
        default: 0.001
        minimum: 1.0e-05
        maximum: 0.1
      decimation:
        type: integer
        description: >-
          Keep every n-th step in the time series; at most 1000 (the paper: 10)
        default: 10
        maximum: 1000
        minimum: 1
      gravity:
        type: number
        description: G in the cost of transport, Eq. (20) (m/s^2)
        default: 9.81
        exclusiveMinimum: 0
      max_speed:
        type: number
        description: A generalised speed above this (m/s, rad/s) marks the run diverged
        default: 50.0
        exclusiveMinimum: 0
    required:
    - dt
    - decimation
    - gravity
    - max_speed
  serpenoid:
    type: object
    description: Serpenoid controller, Eqs. (1)-(4), (7), Table 1
    additionalProperties: false
    properties:
      alpha_h:
        type: number
        description: Joint amplitude alpha_h (rad)
        default: 0.5235987755982988
        minimum: 0
      omega_h:
        type: number
        description: Frequency omega_h (rad/s)
        default: 1.7453292519943295
        exclusiveMinimum: 0
      delta_h:
        type: number
        description: Phase offset between joints delta_h (rad)
        default: 0.6981317007977318
      steering:
        type: object
        description: PI heading control, Eqs. (3)-(4)
        additionalProperties: false
        properties:
          delta:
            type: number
            description: Look-ahead Delta (m)
            default: 0.36
            exclusiveMinimum: 0
          k_p:
            type: number
            description: Proportional gain k_p,0
            default: 0.2
            minimum: 0
          k_i:
            type: number
            description: Integral gain k_I,0 (1/s)
            default: 0.06366197723675814
            minimum: 0
        required:
        - delta
        - k_p
        - k_i
      tactile:
        type: object
        description: Amplitude admittance during contact, Eq. (7)
        additionalProperties: false
        properties:
          c_alpha:
            type: number
            description: Amplitude damping c_alpha (1/s)
            default: 1050.0
            minimum: 0
          k_alpha:
            type: number
            description: Amplitude stiffness k_alpha (1/s^2)
            default: 1500.0
            minimum: 0
          k_T:
            type: number
            description: Tactile gain k_T (rad/s^2)
            default: 500.0
            minimum: 0
        required:
        - c_alpha
        - k_alpha
        - k_T
    required:
    - alpha_h
    - omega_h
    - delta_h
    - steering
    - tactile
  shc:
    type: object
    description: Stable heteroclinic channel movement primitives, Eqs. (8)-(14), (18), Table 2
    additionalProperties: false
    properties:
      alpha:
        type: number
        description: Growth rate alpha
        default: 23.2
        exclusiveMinimum: 0
      beta:
        type: number
        description: Magnitude beta
        default: 1.0
        exclusiveMinimum: 0
      nu:
        type: number
        description: Insensitivity to noise nu
        default: 1.0
        exclusiveMinimum: 0
      tau:
        type: number
        description: Time scale tau
        default: 1.0
        exclusiveMinimum: 0
      x_min:
        type: number
        description: Kernel activity floor
        default: 0.0004
        maximum: 0.1
        exclusiveMinimum: 0
      x_max:
        type: number
        description: Kernel activity ceiling
        default: 1.0
        exclusiveMinimum: 0
      eta:
        type: number
        description: Noise magnitude eta
        default: 1.0e-10
        minimum: 0
      x0:
        type: array
        description: Initial kernel activity x(0) (clipped to the floor)
        default:
        - 0.0093
        - 0.9756
        - 0
        - 0
        - 0
        - 0
        - 0
        - 0
        - 0.0093
        - 0
        - 0
        - 0
        - 0
        - 0
        - 0.45
        - 0.5
        - 0
        - 0
        items:
          type: number
          minimum: 0
          maximum: 1
        minItems: 18
        maxItems: 18
      alpha_phi:
        type: number
        description: Movement-primitive damping alpha_phi, Eq. (11)
        default: 4.0
        minimum: 0
      beta_phi:
        type: number
        description: Movement-primitive stiffness beta_phi, Eq. (11)
        default: 1.0
        minimum: 0
      phi_goal:
        type: number
        description: Joint goal angle phi_goal (rad)
        default: 0.0
      lambda:
        type: array
        description: Weights lambda_1..4 of Eq. (13)
        default:
        - 3.0
        - 3.0
        - 7.0
        - 7.0
        items:
          type: number
        minItems: 4
        maxItems: 4
      steering:
        type: object
        description: PID heading control inside f(x), Eq. (12)
        additionalProperties: false
        properties:
          delta:
            type: number
            description: Look-ahead Delta (m)
            default: 0.36
            exclusiveMinimum: 0
          gains:
            type: array
            description: 'Rows of P: [K_p/T_i, K_p, K_p T_d]'
            default:
            - 0.8
            - 0.4
            - 0.133
            items:
              type: number
              minimum: 0
            minItems: 3
            maxItems: 3
        required:
        - delta
        - gains
      tactile:
        type: object
        description: Tactile rate scaling, Eq. (18)
        additionalProperties: false
        properties:
          k_T:
            type: number
            description: Tactile gain k_T
            default: 0.55
            minimum: 0
        required:
        - k_T
    required:
    - alpha
    - beta
    - nu
    - tau
    - x_min
    - x_max
    - eta
    - x0
    - alpha_phi
    - beta_phi
    - phi_goal
    - lambda
    - steering
    - tactile
  contact:
    type: object
    description: "Walls and friction, \xA72.3.2, Eq. (23)"
    additionalProperties: false
    properties:
      k_wall:
        type: number
        description: Wall stiffness per unit outline length (N/m^2 x m)
        default: 30000.0
        minimum: 0
      c_wall:
        type: number
        description: Wall damping (N s/m)
        default: 500.0
        minimum: 0
      mu_s:
        type: number
        description: Static friction coefficient
        default: 0.8
        minimum: 0
      mu_k:
        type: number
        description: Kinetic friction coefficient
        default: 0.6
        minimum: 0
      v0:
        type: number
        description: Velocity at maximum static friction (m/s)
        default: 0.001
        exclusiveMinimum: 0
      v1:
        type: number
        description: Velocity above which only kinetic friction acts (m/s)
        default: 0.002
        exclusiveMinimum: 0
      dx_segment:
        type: number
        description: >-
          Outline sampling resolution (m); at least 1e-4, a tenth of the finest
          spacing the paper names (0.001 m, §2.3.2), which bounds the contact points
        default: 0.01
        minimum: 1.0e-04
        maximum: 0.1
      substeps:
        type: integer
        description: Contact sub-steps per time step
        default: 1
        minimum: 1
        maximum: 100
      stiction:
        type: string
        enum:
        - explicit
        - implicit
        description: >-
          Reading (SPEC §10) of how the stiction ramp of Eq. (23) (slope mu_s F_N / v0)
          is stepped; §3.2: "frictional forces are overestimated such that the robot
          slows abruptly. In future work, this can be resolved with smaller time steps
          during contact." 'explicit' (SPEC's first choice): Eq. (23) at the step's velocity,
          which chatters (a stuck point's friction flips sign from step to step) unless
          the contact step is small. 'implicit' (the default,
          adopted because it converges in time, docs/fidelity.md §6): the same force, with the ramp's
          damping added to the mass matrix times the (sub-)step, a linearised
          backward-Euler step that neither overshoots nor chatters and converges to
          the explicit motion as the step shrinks (shcsnake.contact).
        default: implicit
      force_factor:
        description: >-
          Reading (SPEC §10) of the factor in F_N. §2.3.2: "points spaced
          dx_segment = 0.001 m apart" and "F_N = (k_wall d_N + c_wall v_N) dx_segment";
          Table 3: "dx_segment 0.01 m". 'spacing' (SPEC): each point's share of the
          outline, so the force per unit length does not depend on the spacing. A
          length (m): that factor at every point whatever the spacing (0.01 with
          dx_segment 0.001 reads the text and Table 3 literally: walls 10x stiffer per
          length).
        default: spacing
        oneOf:
        - const: spacing
        - type: number
          exclusiveMinimum: 0
          maximum: 0.1
    required:
    - k_wall
    - c_wall
    - mu_s
    - mu_k
    - v0
    - v1
    - dx_segment
    - substeps
    - stiction
  controllers:
    type: object
    description: >-
      Controller parameter sets, by name: the one list of controllers (the order of
      their ids is the order of every table, plot and categorical); each names its
      family, a module registered in shcsnake.control (checked by shcsnake.config)
    minProperties: 1
    propertyNames:
      pattern: ^[A-Za-z][A-Za-z0-9_]*$
    additionalProperties:
      $ref: '#/$defs/controller'
    maxProperties: 100
  metrics:
    type: object
    description: "Summary metrics, SPEC \xA75"
    additionalProperties: false
    properties:
      cot_late_start:
        type: number
        description: t_start of Table 4's late COT (s)
        default: 1.0
        minimum: 0
      steady_fraction:
        type: number
        description: Fraction of the run (at its end) used for amplitudes and phases
        default: 0.5
        maximum: 1
        exclusiveMinimum: 0
      v_avg_divisor:
        type: string
        enum:
        - elapsed
        - t_max
        description: >-
          Reading (SPEC §10) of Eq. (19), "v_avg = (1/t_max) sum_{t=t_start}^{t_max}
          (X_CM' dt)_t". 'elapsed' (SPEC): the displacement since t_start over
          t_max - t_start. 't_max': as printed, over t_max. The same when t_start = 0.
        default: elapsed
      cot_distance:
        type: string
        enum:
        - displacement
        - position
        description: >-
          Reading (SPEC §10) of Eq. (20)'s denominator "G m_total X_CM(t_max)".
          'displacement' (SPEC's first choice): X_CM(t_max) - X_CM(t_start).
          'position' (the default, chosen by the sensitivity study, docs/fidelity.md):
          as printed, the position at t_max measured from the start of the run,
          X_CM(t_max) - X_CM(0). The same when t_start = 0.
        default: position
      window:
        type: string
        enum:
        - after_entry
        - whole_run
        description: >-
          Reading (SPEC §10) of the window of the uneven (and S/T) channels' velocity
          and COT, one key for both. 'after_entry' (the default, §2.3.3: "We compute
          the COT and velocity using only time steps after the robot has fully entered
          the uneven section"): both from t_start, the first time the whole robot is
          past the lead-in. 'whole_run' (§2.2.6 "where t_start = 0 s", Eqs. 19-20):
          both from t = 0, lead-in included. The same where t_start = 0 (open water,
          straight channels). Applied to finished runs: no simulation reruns.
        default: after_entry
    required:
    - cot_late_start
    - steady_fraction
  open_water:
    type: object
    description: "Obstacle-free swimming, \xA72.3.1"
    additionalProperties: false
    properties:
      duration:
        type: number
        description: >-
          Run length (s); at most 600, ten times the paper's longest run (60 s),
          which bounds a run's steps and its recorded series
        default: 60.0
        maximum: 600
        exclusiveMinimum: 0
      controllers:
        type: array
        description: Controllers
        default:
        - serpenoid
        - shc_lu
        - shc_anguilliform
        - shc_learned
        uniqueItems: true
        items:
          type: string
        minItems: 1
    required:
    - duration
    - controllers
  straight:
    type: object
    description: "Straight channels, \xA72.3.2"
    additionalProperties: false
    properties:
      duration:
        type: number
        description: >-
          Run length (s); at most 600, ten times the paper's longest run (60 s),
          which bounds a run's steps and its recorded series
        default: 30.0
        maximum: 600
        exclusiveMinimum: 0
      width_min:
        type: number
        description: Narrowest channel (m)
        default: 0.2
        exclusiveMinimum: 0.18
      width_max:
        type: number
        description: >-
          Widest channel (m); at most 2, about three times the paper's 0.7
        default: 0.7
        maximum: 2.0
        exclusiveMinimum: 0
      width_step:
        type: number
        description: >-
          Width step (m); at least 0.001, a tenth of the paper's 0.01 (at most
          about 1,800 widths per controller)
        default: 0.01
        minimum: 0.001
      controllers:
        type: array
        description: Controllers
        default:
        - serpenoid
        - serpenoid_T
        - shc_lu
        - shc_lu_T
        - shc_learned_T
        uniqueItems: true
        items:
          type: string
        minItems: 1
      series_width:
        type: number
        description: >-
          Channel width whose time series is kept for Fig. 8 (m); one of the
          swept widths
        default: 0.3
        maximum: 2.0
        exclusiveMinimum: 0
    required:
    - duration
    - width_min
    - width_max
    - width_step
    - controllers
    - series_width
  bends:
    type: object
    description: "Bend and junction (S and T) channels, the experiment `bends` (issue 22; the paper's future work, section 4: environments with abrupt directional changes or multiple paths, such as S or T-shaped channels)"
    additionalProperties: false
    properties:
      duration:
        type: number
        description: >-
          Run length (s); at most 600, ten times the paper's longest run (60 s),
          which bounds a run's steps and its recorded series
        default: 60.0
        maximum: 600
        exclusiveMinimum: 0
      n_s:
        type: integer
        description: >-
          Number of seeded S channels; at most 10,000, and the walls of all S and
          T channels at most 5,000,000 vertices
        default: 30
        maximum: 10000
        minimum: 0
      n_t:
        type: integer
        description: >-
          Number of seeded T channels; at most 10,000
        default: 30
        maximum: 10000
        minimum: 0
      shards:
        type: integer
        description: "Jobs per controller (the channels are split over them)"
        default: 5
        minimum: 1
      dx:
        type: number
        description: >-
          Vertex spacing along the centre line (m), as uneven.dx; at least 0.001
        default: 0.025
        minimum: 0.001
      sigma:
        type: number
        description: "Standard deviation of a wall step (m), the uneven generator rule"
        default: 0.03
        minimum: 0
      width_min:
        type: number
        description: "Narrowest channel width along the centre line normal (m), the uneven rule"
        default: 0.3
        exclusiveMinimum: 0
      width_max:
        type: number
        description: "Widest channel width (m), the uneven rule"
        default: 0.5
        exclusiveMinimum: 0
      lead_in_length:
        type: number
        description: >-
          Straight lead-in along +x from x = 0 (m); at most 100
        default: 1.5
        maximum: 100
        exclusiveMinimum: 0
      lead_in_width:
        type: number
        description: "Lead-in width (m); also the T junction width across the stem"
        default: 0.5
        exclusiveMinimum: 0
      max_drift:
        type: number
        description: "Largest offset of the walls midline from the centre line (m), a rule of ours keeping the path meaningful"
        default: 0.1
        minimum: 0
      n_bends:
        type: array
        description: >-
          S channels: number of bends [lo, hi], alternating sign (the paper,
          section 4: S-shaped channels; issue 22: two or more opposite bends); at
          most 20
        default: [2, 3]
        items:
          type: integer
          minimum: 0
          maximum: 20
        minItems: 2
        maxItems: 2
      bend_angle:
        type: array
        description: >-
          S channels: bend angle range (deg), drawn uniformly; at most 180
        default: [45.0, 90.0]
        items:
          type: number
          minimum: 0
          maximum: 180
        minItems: 2
        maxItems: 2
      bend_radius:
        type: array
        description: >-
          S channels: centre-line bend radius range (m); at most 20
        default: [0.6, 1.2]
        items:
          type: number
          minimum: 0
          maximum: 20
        minItems: 2
        maxItems: 2
      straight_length:
        type: array
        description: >-
          S channels: straight before each bend, range (m); at most 20
        default: [0.3, 0.8]
        items:
          type: number
          minimum: 0
          maximum: 20
        minItems: 2
        maxItems: 2
      exit_length:
        type: number
        description: >-
          S: straight after the last bend; T: length of each exit (m); at most 100
        default: 4.0
        maximum: 100
        exclusiveMinimum: 0
      stem_length:
        type: number
        description: >-
          T channels: rough stem after the lead-in (m); at most 100
        default: 0.5
        maximum: 100
        minimum: 0
      junction_margin:
        type: number
        description: "T channels: straight walls before the junction and into each exit (m)"
        default: 0.3
        minimum: 0
      exit_depth:
        type: number
        description: "T channels: an exit is taken when the CM is this far along it past the junction centre (m)"
        default: 0.5
        exclusiveMinimum: 0
      steering:
        type: boolean
        description: "Heading control along the centre line (Eq. 3 on the offset from the path); off as in the uneven channels (SPEC section 3)"
        default: false
      tail_start:
        type: number
        description: "x of the tail tip at t = 0 (m)"
        default: 0.1
        minimum: 0
      stall_distance:
        type: number
        description: "Progress categories: stall distance (m), as uneven"
        default: 0.1
        exclusiveMinimum: 0
      stall_time:
        type: number
        description: "Progress categories: stall time (s), as uneven"
        default: 7.2
        exclusiveMinimum: 0
      series_every:
        type: integer
        description: "Keep every n-th row of the series"
        default: 10
        minimum: 1
      controllers:
        type: array
        description: "Controllers run in the S and T channels (the (+T) controllers and the per-joint variants when configured)"
        default: [serpenoid_T, shc_lu_T, shc_learned_T, serpenoid_joint_T, shc_joint_T]
        uniqueItems: true
        items:
          type: string
        minItems: 1
    required: [duration, n_s, n_t, shards, dx, sigma, width_min, width_max, lead_in_length, lead_in_width, max_drift, n_bends, bend_angle, bend_radius, straight_length, exit_length, stem_length, junction_margin, exit_depth, steering, tail_start, stall_distance, stall_time, series_every, controllers]
  uneven:
    type: object
    description: "Uneven channels, \xA72.3.3"
    additionalProperties: false
    properties:
      duration:
        type: number
        description: >-
          Run length (s); at most 600, ten times the paper's longest run (60 s),
          which bounds a run's steps and its recorded series
        default: 60.0
        maximum: 600
        exclusiveMinimum: 0
      n_channels:
        type: integer
        description: >-
          Number of seeded channels; at most 10,000 (the paper: 65), and the walls
          of all of them at most 5,000,000 vertices (n_channels length / dx)
        default: 65
        minimum: 1
        maximum: 10000
      shards:
        type: integer
        description: Jobs per controller
        default: 5
        minimum: 1
      lead_in_length:
        type: number
        description: >-
          Straight lead-in length (m); at most 100
        default: 1.5
        maximum: 100
        exclusiveMinimum: 0
      lead_in_width:
        type: number
        description: Straight lead-in width (m)
        default: 0.5
        exclusiveMinimum: 0
      dx:
        type: number
        description: >-
          Wall vertex spacing (m); at least 0.001, a 25th of the paper's 0.025
        default: 0.025
        minimum: 0.001
      sigma:
        type: number
        description: Random-walk step sd (m)
        default: 0.03
        minimum: 0
      width_min:
        type: number
        description: Minimum distance to the opposite wall (m)
        default: 0.3
        exclusiveMinimum: 0
      width_max:
        type: number
        description: Maximum wall separation (m)
        default: 0.5
        exclusiveMinimum: 0
      width_min_rule:
        type: string
        enum:
        - euclidean
        - vertical
        description: >-
          Reading (SPEC §10) of §2.3.3: "If the distance between y_upper,i or
          y_lower,i and any point on the opposite boundary is less than the minimum
          channel width W_min ... the i-th upper and lower points are replaced.
          Similarly, the i-th points are regenerated if the distance between y_upper,i
          and y_lower,i exceeds W_max". 'euclidean' (SPEC's first choice): the distance
          from each new point to the opposite polyline. 'vertical' (the default, chosen
          by the sensitivity study, docs/fidelity.md): the W_min check made the same
          way as the W_max one, between y_upper,i and y_lower,i at the same x.
        default: vertical
      length:
        type: number
        description: >-
          Total channel length (m); at most 200, about 14 times the paper's 14 m
          (longer than any 600 s run swims)
        default: 14.0
        maximum: 200
        exclusiveMinimum: 0
      stall_distance:
        type: number
        description: Forward progress below this is a stall (m)
        default: 0.1
        exclusiveMinimum: 0
      stall_time:
        type: number
        description: Stall duration (s)
        default: 7.2
        exclusiveMinimum: 0
      controllers:
        type: array
        description: Controllers
        default:
        - serpenoid
        - serpenoid_T
        - shc_lu
        - shc_lu_T
        - shc_learned_T
        uniqueItems: true
        items:
          type: string
        minItems: 1
      tail_start:
        type: number
        description: x of the tail tip at t = 0 (m); the lead-in starts at x = 0
        default: 0.1
        minimum: 0
      series_every:
        type: integer
        description: Keep every n-th recorded sample of uneven-channel time series
        default: 10
        minimum: 1
    required:
    - duration
    - n_channels
    - shards
    - lead_in_length
    - lead_in_width
    - dx
    - sigma
    - width_min
    - width_max
    - length
    - stall_distance
    - stall_time
    - controllers
    - tail_start
    - series_every
  learning:
    type: object
    description: "Gradient descent on the SHC weights, \xA72.2.6"
    additionalProperties: false
    properties:
      duration:
        type: number
        description: >-
          Evaluation run length (s); at most 600, ten times the paper's longest run (60 s),
          which bounds a run's steps and its recorded series
        default: 10.0
        maximum: 600
        exclusiveMinimum: 0
      learning_rate:
        type: number
        description: eta_learn
        default: 0.01
        exclusiveMinimum: 0
      fd_step:
        type: number
        description: Central finite-difference step
        default: 0.01
        exclusiveMinimum: 0
      tolerance:
        type: number
        description: Stop when max |d lambda| <= this
        default: 0.01
        exclusiveMinimum: 0
      max_iterations:
        type: integer
        description: >-
          Iteration cap; at most 10,000 (the paper: 300; a cap only, the stop rule
          ends the descent, SPEC §6); 0 keeps the starting weights (evaluated, not
          learned)
        default: 1000
        maximum: 10000
        minimum: 0
      cost_cot_weight:
        type: number
        description: Weight of |COT| in Eq. (21)
        default: 5000.0
        minimum: 0
      cost_velocity_weight:
        type: number
        description: Weight of v_avg in Eq. (21)
        default: 5000.0
        minimum: 0
      cot_norm:
        type: string
        enum:
        - scalar
        - joint_l2
        description: >-
          Reading (SPEC §10) of "cost = 5000 ||COT|| - 5000 v_avg" (Eq. 21).
          'scalar' (SPEC's first choice): |COT| of Eq. (20). 'joint_l2' (the
          default, chosen by the sensitivity study, docs/fidelity.md): the Euclidean
          norm of the per-joint COT vector, each joint's sum_t |u_i phi_i'| dt over
          G m_total X_CM (their sum is the scalar COT).
        default: joint_l2
      controller:
        type: string
        description: Controller whose weights are learned
        default: shc_lu_T
    required:
    - duration
    - learning_rate
    - fd_step
    - tolerance
    - max_iterations
    - cost_cot_weight
    - cost_velocity_weight
    - controller
  stats:
    type: object
    description: "Statistics, \xA72.3.3"
    additionalProperties: false
    properties:
      n_resamples:
        type: integer
        description: >-
          Bootstrap resamples; at most 100,000, ten times the paper's 10,000
          (memory grows with them)
        default: 10000
        maximum: 100000
        minimum: 10
      confidence:
        type: number
        description: Confidence level
        default: 0.95
        maximum: 0.9999
        exclusiveMinimum: 0
      alpha:
        type: number
        description: Significance level
        default: 0.05
        maximum: 0.5
        exclusiveMinimum: 0
      power_effect_size:
        type: number
        description: >-
          Cohen's f for the power analysis; in [0.01, 1] (the paper: 0.25; outside,
          the sample size has no finite answer)
        default: 0.25
        maximum: 1
        minimum: 0.01
      power_target:
        type: number
        description: >-
          Target power; in [0.5, 0.9999] (the paper: 0.95)
        default: 0.95
        minimum: 0.5
        maximum: 0.9999
      power_alpha:
        type: number
        description: >-
          Alpha of the power analysis; in [0.0001, 0.5] (the paper: 0.05)
        default: 0.05
        minimum: 0.0001
        maximum: 0.5
    required:
    - n_resamples
    - confidence
    - alpha
    - power_effect_size
    - power_target
    - power_alpha
  screening:
    type: object
    description: >-
      The screening study (issue 31 §3, SPEC §12; snakemake screening, not in `all`):
      Morris elementary effects (SALib) of the parameters the paper leaves open or
      states loosely on the uneven experiment's Table 5 quantities. A diagnostic: its
      findings never set a default. Optional; ranges justified in docs/screening.md
    additionalProperties: false
    properties:
      trajectories:
        type: integer
        description: >-
          r, the Morris trajectories (SALib.sample.morris.sample's N); the design has
          r (k + 1) points for k parameters, plus the base point (the config itself)
        default: 8
        minimum: 1
        maximum: 200
      levels:
        type: integer
        description: >-
          p, the grid levels of every parameter (even, as Morris' design needs); a
          trajectory's step moves one parameter by p / (2 (p - 1)) of its range
        default: 4
        minimum: 2
        maximum: 20
        multipleOf: 2
      n_channels:
        type: integer
        description: >-
          Channels per point: the first N channels of the primary draw (the study's
          own seed streams), each run by every controller of uneven.controllers
        default: 20
        minimum: 1
        maximum: 10000
      n_resamples:
        type: integer
        description: Bootstrap resamples of mu*'s confidence interval (SALib's analyze)
        default: 1000
        minimum: 10
      conf_level:
        type: number
        description: Confidence level of mu_star_conf
        default: 0.95
        exclusiveMinimum: 0
        maximum: 0.9999
      parameters:
        type: array
        description: >-
          The screened config keys, in design order. A number between low and high,
          on a linear or a logarithmic scale, or one of values (a reading's levels,
          e.g. contact.force_factor: the Morris grid's levels are split evenly among
          them). Every point's config must validate (shcsnake.screening)
        minItems: 1
        items:
          type: object
          additionalProperties: false
          properties:
            key:
              type: string
              description: A dotted config key (e.g. contact.k_wall)
              pattern: ^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)+$
            low:
              type: number
              description: Lower end of the range (the key's unit)
            high:
              type: number
              description: Upper end of the range (the key's unit)
            scale:
              type: string
              enum: [lin, log]
              description: Levels evenly spaced in the value (lin) or its logarithm (log)
            values:
              type: array
              description: The key's values (levels); strings or numbers
              minItems: 2
              items:
                type: [string, number]
          oneOf:
          - required: [key, low, high, scale]
            not: {required: [values]}
          - required: [key, values]
            not: {anyOf: [{required: [low]}, {required: [high]}, {required: [scale]}]}
    required:
    - trajectories
    - levels
    - n_channels
    - n_resamples
    - conf_level
    - parameters
  videos:
    type: object
    description: Supplementary Videos S1-S3 (snakemake videos). Optional, and not part
      of the model; absent, the videos are GIFs
    additionalProperties: false
    properties:
      format:
        type: string
        enum:
        - gif
        - mp4
        description: Video file format; mp4 needs ffmpeg on PATH
        default: gif
required:
- seed
- replicates
- robot
- fluid
- motor
- sim
- serpenoid
- shc
- contact
- controllers
- metrics
- open_water
- straight
- uneven
- learning
- stats
