# shcsnake — full-scale reproduction of Mohammadi et al. (2025), Frontiers in Electronics.
# Every physical and controller parameter of the paper's Tables 1–3 lives here;
# SPEC.md (shared/) fixes the conventions. Units are SI unless noted. Where the paper's
# words allow more than one model, the key is a "reading" (SPEC §10); its value here is
# the one the sensitivity study chose (docs/fidelity.md §6), the alternatives are the
# overlays in config/readings/.
# The packaged defaults (src/shcsnake/data/config.yaml), the one source of them:
# config/config.yaml is the same file for the workflow (a test keeps the two equal, and
# each key's schema default equal to its value here). Validated against
# src/shcsnake/data/config.schema.yaml (with the fragments of any plugins) before
# anything runs.

seed: 1507644               # root of every SeedSequence (doi suffix of the paper)
replicates: 5               # channel draws judged (SPEC §11): the study's own + 4 redrawn

robot:                      # Table 3; links numbered tail (1) -> head (6)
  half_length: [0.09, 0.09, 0.09, 0.09, 0.09, 0.11]   # l_i (m)
  mass: [0.5, 0.5, 0.5, 0.5, 0.5, 0.94]               # m_i (kg)
  e1: 0.09                  # major radius (m); robot width 2 e1
  e2: 0.035                 # minor radius (m)

fluid:                      # Table 3, Kelasidi et al. (2017)
  density: 1000.0           # rho_f (kg/m^3)
  C_A: 1.0                  # added mass coefficient
  C_M: 1.0                  # added inertia coefficient
  C_f: 0.03                 # drag coefficient along the link axis
  C_D: 2.0                  # drag coefficient perpendicular to the link
  added_mass: true          # SPEC §2 configurable: normal added mass on/off
  added_mass_form: kirchhoff # reading of §2.3.1 "irrotational": kelasidi | kirchhoff (SPEC §10)

motor:                      # Eq. (5)
  k_p: 50.0
  k_d: 0.5

sim:
  dt: 0.001                 # s; plant, SHC and movement primitive share it
  decimation: 10            # keep every 10th step in the time series
  gravity: 9.81             # G in Eq. (20)
  max_speed: 50.0           # |q̇| above this (m/s or rad/s) = diverged

serpenoid:                  # Eq. (1), Table 1
  alpha_h: 0.5235987755982988   # pi/6 rad
  omega_h: 1.7453292519943295   # 5 pi/9 rad/s
  delta_h: 0.6981317007977318   # 2 pi/9 rad
  steering:                 # Eqs. (3)-(4), PI
    delta: 0.36             # Delta = 4 l (m)
    k_p: 0.2
    k_i: 0.06366197723675814    # 0.2/pi
  tactile:                  # Eq. (7)
    c_alpha: 1050.0
    k_alpha: 1500.0
    k_T: 500.0

shc:                        # Eqs. (8)-(14), (18), Table 2
  alpha: 23.2               # growth rate
  beta: 1.0                 # magnitude
  nu: 1.0                   # insensitivity to noise
  tau: 1.0                  # time scale
  x_min: 0.0004             # kernel floor (Table 2; the text says 0.0005)
  x_max: 1.0
  eta: 1.0e-10              # noise magnitude
  x0: [0.0093, 0.9756, 0, 0, 0, 0, 0, 0, 0.0093, 0, 0, 0, 0, 0, 0.45, 0.5, 0, 0]
  alpha_phi: 4.0            # Eq. (11)
  beta_phi: 1.0
  phi_goal: 0.0
  lambda: [3.0, 3.0, 7.0, 7.0]  # lambda_1..4 of Eq. (13) (the text's values)
  steering:                 # Eq. (12), PID gains [K_p/T_i, K_p, K_p T_d]
    delta: 0.36
    gains: [0.8, 0.4, 0.133]
  tactile:
    k_T: 0.55               # Eq. (18)

contact:                    # §2.3.2, Eq. (23), Table 3
  k_wall: 30000.0           # N/m (per unit length of outline)
  c_wall: 500.0             # N s/m
  mu_s: 0.8
  mu_k: 0.6
  v0: 0.001                 # m/s
  v1: 0.002                 # m/s
  dx_segment: 0.01          # outline sampling (m)
  substeps: 1               # contact sub-steps per dt
  stiction: implicit        # reading of §3.2: explicit (Eq. 23 as stepped) | implicit (no chatter)
  force_factor: spacing     # reading: F_N factor = each point's spacing (SPEC) | a length (m)

controllers:                # parameter sets; id: the stable seed id and the order (unique)
  serpenoid:        {id: 0, family: serpenoid, tactile: false}
  serpenoid_T:      {id: 1, family: serpenoid, tactile: true}
  shc_lu:           {id: 2, family: shc, weights: lateral_undulation, tactile: false}
  shc_lu_T:         {id: 3, family: shc, weights: lateral_undulation, tactile: true}
  shc_learned_T:    {id: 4, family: shc, weights: learned, tactile: true}
  shc_anguilliform: {id: 5, family: shc, weights: anguilliform, tactile: false}
  shc_learned:      {id: 6, family: shc, weights: learned, tactile: false}
  # beyond the paper (docs/future.md): tactile adaptation per joint, not in the paper's
  # experiments
  serpenoid_joint_T: {id: 7, family: serpenoid, tactile: joint}
  shc_joint_T:       {id: 8, family: shc, weights: lateral_undulation, tactile: joint}

metrics:
  cot_late_start: 1.0       # s; Table 4's "COT after t = 1 s"
  steady_fraction: 0.5      # amplitudes/phases from the last half of a run
  v_avg_divisor: elapsed    # reading of Eq. (19): t_max - t_start (SPEC) | t_max (printed)
  cot_distance: position    # reading of Eq. (20): position (printed; chosen) | displacement (SPEC)
  window: after_entry       # uneven v and COT from: after_entry (§2.3.3) | whole_run (t_start = 0)

open_water:                 # §2.3.1
  duration: 60.0
  controllers: [serpenoid, shc_lu, shc_anguilliform, shc_learned]

straight:                   # §2.3.2
  duration: 30.0
  width_min: 0.20
  width_max: 0.70
  width_step: 0.01
  series_width: 0.30        # keep the time series of this width (Fig. 8)
  controllers: [serpenoid, serpenoid_T, shc_lu, shc_lu_T, shc_learned_T]

uneven:                     # §2.3.3
  duration: 60.0
  n_channels: 65
  shards: 5                 # channels per controller are split into this many jobs
  lead_in_length: 1.5
  lead_in_width: 0.5
  dx: 0.025
  sigma: 0.03
  width_min: 0.30
  width_max: 0.50
  width_min_rule: vertical  # reading of §2.3.3: vertical (as W_max; chosen) | euclidean (SPEC)
  length: 14.0              # total channel length (m)
  stall_distance: 0.1       # progress categories (m)
  stall_time: 7.2           # s
  tail_start: 0.1           # x of the tail tip at t = 0 (m); the lead-in spans [0, 1.5]
  series_every: 10          # thin the kept time series to every 10th sample (0.1 s)
  controllers: [serpenoid, serpenoid_T, shc_lu, shc_lu_T, shc_learned_T]

bends:                      # issue 22, the paper's §4 future work: bend (S) and junction (T) channels
  duration: 60.0            # s per run, as the uneven channels
  n_s: 30                   # seeded S channels
  n_t: 30                   # seeded T channels
  shards: 5                 # jobs per controller (channels split over them)
  dx: 0.025                 # vertex spacing along the centre line (m), as uneven.dx
  sigma: 0.03               # wall step sd (m), as uneven.sigma
  width_min: 0.30           # m, as uneven.width_min (measured along the normal)
  width_max: 0.50           # m, as uneven.width_max
  lead_in_length: 1.5       # straight lead-in along +x from x = 0 (m)
  lead_in_width: 0.5        # m; also the T junction's width across the stem
  max_drift: 0.1            # largest offset of the walls' midline from the centre line (m)
  n_bends: [2, 3]           # S: bends of alternating sign ("two or more opposite bends")
  bend_angle: [45.0, 90.0]  # S: each bend's angle (deg), drawn uniformly
  bend_radius: [0.6, 1.2]   # S: each bend's centre-line radius (m)
  straight_length: [0.3, 0.8]  # S: straight before each bend (m)
  exit_length: 4.0          # S: straight after the last bend; T: each exit's length (m)
  stem_length: 0.5          # T: rough stem after the lead-in (m)
  junction_margin: 0.3      # T: straight walls before the junction and into each exit (m)
  exit_depth: 0.5           # T: an exit is taken when the CM is this far along it (m)
  steering: false           # heading control along the path (off, as in the uneven channels)
  tail_start: 0.1           # x of the tail tip at t = 0 (m)
  stall_distance: 0.1       # progress categories (m), as uneven
  stall_time: 7.2           # s
  series_every: 10          # thin the kept series to every 10th sample
  controllers: [serpenoid_T, shc_lu_T, shc_learned_T, serpenoid_joint_T, shc_joint_T]

learning:                   # §2.2.6
  duration: 10.0
  learning_rate: 0.01
  fd_step: 0.01
  tolerance: 0.01
  max_iterations: 1000        # a cap only: the stop rule ends the descent (SPEC §6)
  cost_cot_weight: 5000.0
  cost_velocity_weight: 5000.0
  cot_norm: joint_l2        # reading of ||COT|| in Eq. (21): joint_l2 (chosen) | scalar (SPEC)
  controller: shc_lu_T

stats:                      # §2.3.3, §3.3
  n_resamples: 10000
  confidence: 0.95
  alpha: 0.05
  power_effect_size: 0.25
  power_target: 0.95
  power_alpha: 0.05

screening:                  # issue 31 §3, SPEC §12: Morris elementary effects (SALib) of what
                            # the paper leaves open or states loosely, on Table 5's quantities;
                            # a diagnostic, never a default. snakemake --cores 2 screening
                            # (not in `all`); ranges justified in docs/screening.md
  trajectories: 8           # r: Morris trajectories; points r (k + 1), plus the base point
  levels: 4                 # p: grid levels (even); a step moves a parameter p / (2 (p - 1))
                            # of its range (2/3 at p = 4)
  n_channels: 20            # the first N channels of the primary draw, per point
  n_resamples: 1000         # bootstrap resamples of mu*'s confidence interval (SALib)
  conf_level: 0.95          # level of mu_star_conf
  parameters:               # key (dotted), low/high (scale lin | log), or values (levels)
    - {key: contact.k_wall, low: 9500.0, high: 95000.0, scale: log}
        # Table 3 / §2.3.2 "30,000 N/m", but it multiplies dx_segment, 0.001 m in the
        # text and 0.01 m in Table 3: the stiffness per length is loose by 10x -> one
        # decade, log-centred on 3e4
    - {key: contact.c_wall, low: 160.0, high: 1600.0, scale: log}
        # "500 N/(m·s)" in the text, "N·s/m" in Table 3 (units disagree), and the same
        # ·dx_segment factor of 10 -> one decade, log-centred on 500
    - {key: contact.force_factor, values: [spacing, 0.01]}
        # SPEC §10's reading of "F_N = (...)·dx_segment": each point's spacing, or the
        # fixed 0.01 m of Table 3 (overlay contact_literal); a 0/1 factor
    - {key: contact.dx_segment, low: 0.001, high: 0.01, scale: log}
        # "points spaced dx_segment = 0.001 m apart" (§2.3.2) vs Table 3's 0.01 m
    - {key: contact.mu_s, low: 0.6, high: 1.0, scale: lin}
        # "mu_s = 0.8": no surface material is named; kept >= mu_k's range so F_S >= F_C
        # as Eq. (23)'s stiction (Marques et al. 2016) needs
    - {key: contact.mu_k, low: 0.3, high: 0.6, scale: lin}
        # "mu_k = 0.6": as mu_s; down to half
    - {key: contact.v0, low: 0.0005, high: 0.0015, scale: log}
        # "v0 = 0.001 m/s": a regularisation speed of the "linear model with stiction"
        # (§3.2: "can be resolved with smaller time steps"); kept below v1's range
    - {key: contact.v1, low: 0.0016, high: 0.004, scale: log}
        # "v1 = 0.002 m/s": as v0, up to twice
    - {key: serpenoid.tactile.k_T, low: 250.0, high: 750.0, scale: lin}
        # Table 1 "k_r = 500" (Eq. 7's k_T): +-50 %; in sustained contact Eq. (7) gives
        # alpha_h = pi/6 - k_T/k_alpha, a narrowed gait only for k_T < k_alpha pi/6 = 785
    - {key: shc.tactile.k_T, low: 0.275, high: 0.825, scale: lin}
        # "k_T = 0.55" (Eq. 18), stated without derivation: +-50 %
    - {key: motor.k_p, low: 25.0, high: 75.0, scale: lin}
        # "k_p = 50 ... as in Kelasidi et al. (2014)", not derived: +-50 %
    - {key: motor.k_d, low: 0.25, high: 0.75, scale: lin}
        # "k_d = 0.5", as k_p: +-50 %
    - {key: uneven.sigma, low: 0.02, high: 0.045, scale: lin}
        # "N(mu = 0, sigma = 0.03)"; the text's own check, centre lines that "shift
        # laterally up to 1.6-3.0 robot widths over a single length of the robot", is
        # 1.44-2.77 in ours: -1/3 .. +1/2
    - {key: uneven.width_min, low: 0.27, high: 0.36, scale: lin}
        # "W_min = 0.30 m (1.7 times robot width)", 1.7 x 0.18 = 0.306, measured by a
        # rule the text states loosely (SPEC §10): 1.5 .. 2.0 robot widths
    - {key: uneven.width_max, low: 0.5, high: 0.6, scale: lin}
        # "W_max = 0.5 m (2.8 times robot width)" = 0.504 m; not below the lead-in's
        # 0.5 m (the generator needs W_min <= lead-in width <= W_max): 2.8 .. 3.3 widths
    - {key: uneven.tail_start, low: 0.0, high: 0.38, scale: lin}
        # "The robot begins completely straight, at rest, and inside the channel": the
        # tail tip from the entrance (x = 0) until the head (1.12 m on) reaches the end
        # of the 1.5 m lead-in; sets the run-up to the uneven section, as the lead-in's
        # length would

# videos:                   # Supplementary Videos S1-S3 (snakemake videos), optional
#   format: mp4             # gif (default) or mp4 (needs ffmpeg)
