# The paper's results as claims: every number and statement of §3.1–3.3, the
# Discussion (§4) and Tables 4–5 that the fidelity scorecard (shcsnake.scorecard,
# `shcsnake scorecard`, results/fidelity.md) checks against ours.
#
# One entry per claim, grouped by section (the order here is the scorecard's order):
#
#   id         stable id (section prefix ow/t4/st/un/t5/disc, then what and whom)
#   statement  the paper's claim, short, in its words; the unit of our value in ()
#   paper      the paper's value: a number, a word ("> 0", "similar"), or a cell of the
#              paper's Table 4 or 5 as held in shcsnake.tables (PAPER_TABLE4/5):
#              {table4: [controller, column]}, {table5: [controller, column]},
#              optionally {..., minus: [controller, column]} (difference of two cells)
#   metric     a named function of shcsnake.claim_metrics (METRICS) that computes
#              our value from the pipeline's tables (runs.parquet, stats/, learning/,
#              channels/); its docstring says what it computes
#   args       that function's keyword arguments
#   check      how the claim is decided (shcsnake.scorecard.Check):
#                {rel: f}              |ours − paper| ≤ f |paper|
#                {abs: x, unit: u}     |ours − paper| ≤ x
#                sign | {sign: pp}     same sign as the paper (and within pp)
#                {above: x} {below: x} {at_least: x} {within: x}   (|ours| ≤ x)
#                pval                  same conclusion at α = 0.05 as the paper's p
#                flag                  the metric's own condition (e.g. "is greatest")
#
# Nothing here is tuned to our results: the paper's values are the paper's, the
# tolerances are the scorecard's rules (its Markdown header states them).

sections:
  - section: "3.1.1 Lateral undulation (open water)"
    claims:
      - id: ow.lu.v_comparable
        statement: "v_serpenoid ≈ v_LU-SHC ≈ 0.28 m/s: LU-SHC speed vs serpenoid (%)"
        paper: -1.06  # 100 (0.281/0.284 − 1), Table 4 velocities
        metric: percent_change
        args: {a: shc_lu, b: serpenoid, column: v_avg}
        check: {within: 5, unit: " %"}
      - id: ow.lu.cot1_better
        statement: "LU-SHC slightly better steady-state efficiency (COT₁ 0.087 vs 0.097), % diff"
        paper: -10.31  # 100 (0.087/0.097 − 1)
        metric: percent_change
        args: {a: shc_lu, b: serpenoid, column: cot_after_1s}
        check: sign
      - id: ow.serp.transient_30pct
        statement: "serpenoid overall COT 0.126 is 30 % above its steady-state value"
        paper: 30.0
        metric: percent_change
        args: {a: serpenoid, b: serpenoid, column: cot, column_b: cot_after_1s}
        check: {sign: 5}
      - id: ow.lu.transient_1pct
        statement: "LU-SHC overall COT only 1 % above its steady-state value"
        paper: 1.0
        metric: percent_change
        args: {a: shc_lu, b: shc_lu, column: cot, column_b: cot_after_1s}
        check: {abs: 3, unit: " pp"}
      - id: ow.lu.overall_cot_lower
        statement: "SHC avoids the transient cost: overall COT LU-SHC vs serpenoid (%)"
        paper: -30.16  # 100 (0.088/0.126 − 1), Table 4 overall COT
        metric: percent_change
        args: {a: shc_lu, b: serpenoid, column: cot}
        check: sign
      - id: ow.lu.amp_similar
        statement: "SHC produces joint oscillations similar to serpenoid's: mean amplitude (%)"
        paper: similar
        metric: mean_amplitude_change
        args: {a: shc_lu, b: serpenoid}
        check: {within: 15, unit: " %"}
      - id: ow.serp.amp_near_30
        statement: "serpenoid joint amplitudes differ (slightly) from α_h = 30°: mean (deg)"
        paper: 30.0
        metric: mean_amplitude
        args: {controller: serpenoid}
        check: {rel: 0.2}
      - id: ow.lu.amp_near_30
        statement: "LU-SHC joint amplitudes differ (slightly) from α_h = 30°: mean (deg)"
        paper: 30.0
        metric: mean_amplitude
        args: {controller: shc_lu}
        check: {rel: 0.2}
  - section: "3.1.2 Anguilliform gait"
    claims:
      - id: ow.angu.g5
        statement: "anterior-joint weights scaled by g₅ = 14 % (weight amplitude ratio, %)"
        paper: 14.0
        metric: weight_amplitude_ratio
        args: {weights: anguilliform, reference: lu, joint: 5}
        check: {rel: 0.05}
      - id: ow.angu.amp5_lu
        statement: "LU-SHC anterior (joint 5) amplitude (deg)"
        paper: 29.5
        metric: open_water
        args: {controller: shc_lu, column: amp_5}
        check: {rel: 0.1}
      - id: ow.angu.amp5_angu
        statement: "anguilliform anterior (joint 5) amplitude (deg)"
        paper: 4.0
        metric: open_water
        args: {controller: shc_anguilliform, column: amp_5}
        check: {rel: 0.25}
      - id: ow.angu.amp5_ratio
        statement: "anterior amplitude anguilliform / LU = 13.6 % (≈ g₅)"
        paper: 13.6
        metric: percent_ratio
        args: {a: shc_anguilliform, b: shc_lu, column: amp_5}
        check: {abs: 3, unit: " pp"}
      - id: ow.angu.amp_decreasing
        statement: "anguilliform joint amplitudes decrease from tail to head (like the weights)"
        paper: decreasing
        metric: amplitudes_decrease
        args: {controller: shc_anguilliform}
        check: flag
      - id: ow.angu.slower
        statement: "anguilliform swims slower (0.166 m/s) than LU-SHC: % diff"
        paper: -40.93  # 100 (0.166/0.281 − 1), Table 4 velocities
        metric: percent_change
        args: {a: shc_anguilliform, b: shc_lu, column: v_avg}
        check: sign
      - id: ow.angu.eff_vs_serp
        statement: "anguilliform 26.1 % more efficient than serpenoid (COT₁ 0.0718 vs 0.0972)"
        paper: 26.1
        metric: percent_reduction
        args: {a: shc_anguilliform, b: serpenoid, column: cot_after_1s}
        check: {sign: 5}
      - id: ow.angu.eff_vs_lu
        statement: "anguilliform 17 % more efficient than LU-SHC (COT₁ 0.0718 vs 0.0867)"
        paper: 17.0
        metric: percent_reduction
        args: {a: shc_anguilliform, b: shc_lu, column: cot_after_1s}
        check: {sign: 5}
      - id: ow.weights.lu_40
        statement: "LU-SHC peak weights consistently 40° apart (Δδ^w, deg; all within ±2°)"
        paper: 40.0
        metric: weight_phase_offsets
        args: {weights: lu, target: 40.0, tolerance: 2.0}
        check: {abs: 2, unit: "°"}
      - id: ow.weights.angu_40
        statement: "anguilliform peak weights consistently 40° apart (Δδ^w, deg)"
        paper: 40.0
        metric: weight_phase_offsets
        args: {weights: anguilliform, target: 40.0, tolerance: 2.0}
        check: {abs: 2, unit: "°"}
  - section: "3.1.3 Learned gait"
    claims:
      - id: ow.learned.faster
        statement: "learned SHC 12.3 % faster than LU-SHC (0.32 m/s)"
        paper: 12.3
        metric: percent_change
        args: {a: shc_learned, b: shc_lu, column: v_avg}
        check: {sign: 5}
      - id: ow.learned.cot1_up
        statement: "steady-state COT rises from 0.087 (LU) to 0.10 (learned): % diff"
        paper: 14.94  # 100 (0.10/0.087 − 1)
        metric: percent_change
        args: {a: shc_learned, b: shc_lu, column: cot_after_1s}
        check: sign
      - id: ow.learned.weight_amps
        statement: "learned weights: higher amplitude at posterior joints (1–2), lower at anterior joints (4–5) than LU"
        paper: "post. ↑, ant. ↓"
        metric: learned_weight_amplitudes
        check: flag
      - id: ow.learned.amp_slope
        statement: "learned joint amplitudes decrease gradually towards the head (slope)"
        paper: "< 0"
        metric: amplitude_slope
        args: {controller: shc_learned}
        check: {below: 0, unit: "°/joint"}
      - id: ow.weights.learned_30
        statement: "learned weight phase offsets mostly near 30° (median Δδ^w, deg)"
        paper: 30.0
        metric: median_weight_phase_offset
        args: {weights: learned}
        check: {abs: 5, unit: "°"}
      - id: ow.phase_pred.shc_lu
        statement: "Lateral Undulation SHC: weight phase offsets predict joint phase offsets (mean |Δδ − Δδ^w|, deg)"
        paper: small
        metric: phase_prediction
        args: {controller: shc_lu, weights: lu}
        check: {below: 10, unit: "°"}
      - id: ow.phase_pred.shc_anguilliform
        statement: "Anguilliform SHC: weight phase offsets predict joint phase offsets (mean |Δδ − Δδ^w|, deg)"
        paper: small
        metric: phase_prediction
        args: {controller: shc_anguilliform, weights: anguilliform}
        check: {below: 10, unit: "°"}
      - id: ow.phase_pred.shc_learned
        statement: "Learned SHC: weight phase offsets predict joint phase offsets (mean |Δδ − Δδ^w|, deg)"
        paper: small
        metric: phase_prediction
        args: {controller: shc_learned, weights: learned}
        check: {below: 10, unit: "°"}
  - section: "Table 4 Obstacle-free swimming"
    claims:
      - id: t4.v_avg.serpenoid
        statement: "Serpenoid: average velocity (m/s) (§3.1.1: ≈ 0.28)"
        paper: {table4: [serpenoid, v_avg]}
        metric: open_water
        args: {controller: serpenoid, column: v_avg}
        check: {rel: 0.1}
      - id: t4.cot.serpenoid
        statement: "Serpenoid: overall COT (§3.1.1: 0.126)"
        paper: {table4: [serpenoid, cot]}
        metric: open_water
        args: {controller: serpenoid, column: cot}
        check: {rel: 0.1}
      - id: t4.cot_after_1s.serpenoid
        statement: "Serpenoid: COT after t = 1 s (§3.1.1: 0.097; §3.1.2: 0.0972)"
        paper: {table4: [serpenoid, cot_after_1s]}
        metric: open_water
        args: {controller: serpenoid, column: cot_after_1s}
        check: {rel: 0.1}
      - id: t4.v_avg.shc_lu
        statement: "Lateral Undulation SHC: average velocity (m/s) (§3.1.1: ≈ 0.28)"
        paper: {table4: [shc_lu, v_avg]}
        metric: open_water
        args: {controller: shc_lu, column: v_avg}
        check: {rel: 0.1}
      - id: t4.cot.shc_lu
        statement: "Lateral Undulation SHC: overall COT"
        paper: {table4: [shc_lu, cot]}
        metric: open_water
        args: {controller: shc_lu, column: cot}
        check: {rel: 0.1}
      - id: t4.cot_after_1s.shc_lu
        statement: "Lateral Undulation SHC: COT after t = 1 s (§3.1.1/§3.1.3: 0.087; §3.1.2: 0.0867)"
        paper: {table4: [shc_lu, cot_after_1s]}
        metric: open_water
        args: {controller: shc_lu, column: cot_after_1s}
        check: {rel: 0.1}
      - id: t4.v_avg.shc_anguilliform
        statement: "Anguilliform SHC: average velocity (m/s) (§3.1.2: 0.166)"
        paper: {table4: [shc_anguilliform, v_avg]}
        metric: open_water
        args: {controller: shc_anguilliform, column: v_avg}
        check: {rel: 0.1}
      - id: t4.cot.shc_anguilliform
        statement: "Anguilliform SHC: overall COT"
        paper: {table4: [shc_anguilliform, cot]}
        metric: open_water
        args: {controller: shc_anguilliform, column: cot}
        check: {rel: 0.1}
      - id: t4.cot_after_1s.shc_anguilliform
        statement: "Anguilliform SHC: COT after t = 1 s (§3.1.2: 0.0718)"
        paper: {table4: [shc_anguilliform, cot_after_1s]}
        metric: open_water
        args: {controller: shc_anguilliform, column: cot_after_1s}
        check: {rel: 0.1}
      - id: t4.v_avg.shc_learned
        statement: "Learned SHC: average velocity (m/s) (§3.1.3: 0.32)"
        paper: {table4: [shc_learned, v_avg]}
        metric: open_water
        args: {controller: shc_learned, column: v_avg}
        check: {rel: 0.1}
      - id: t4.cot.shc_learned
        statement: "Learned SHC: overall COT"
        paper: {table4: [shc_learned, cot]}
        metric: open_water
        args: {controller: shc_learned, column: cot}
        check: {rel: 0.1}
      - id: t4.cot_after_1s.shc_learned
        statement: "Learned SHC: COT after t = 1 s (§3.1.3: 0.10)"
        paper: {table4: [shc_learned, cot_after_1s]}
        metric: open_water
        args: {controller: shc_learned, column: cot_after_1s}
        check: {rel: 0.1}
  - section: "3.2 Straight channels"
    claims:
      - id: st.narrowest_backwards
        statement: "all controllers move backwards in the narrowest channel (max v, m/s)"
        paper: "< 0"
        metric: narrowest_max_velocity
        check: {below: 0, unit: " m/s"}
      - id: st.forward_lower_width.serpenoid
        statement: "Serpenoid (+T) makes forward progress at a lower width than Serpenoid (first forward width, m)"
        paper: lower
        metric: first_forward_width
        args: {base: serpenoid}
        check: flag
      - id: st.forward_lower_width.shc_lu
        statement: "Lateral Undulation SHC (+T) makes forward progress at a lower width than Lateral Undulation SHC (first forward width, m)"
        paper: lower
        metric: first_forward_width
        args: {base: shc_lu}
        check: flag
      - id: st.tactile_faster.serpenoid
        statement: "Serpenoid (+T) keeps a higher velocity than Serpenoid (mean v difference over widths, m/s)"
        paper: "> 0"
        metric: straight_velocity_gap
        args: {a: serpenoid_T, b: serpenoid}
        check: {above: 0, unit: " m/s"}
      - id: st.tactile_faster.shc_lu
        statement: "Lateral Undulation SHC (+T) keeps a higher velocity than Lateral Undulation SHC (mean v difference over widths, m/s)"
        paper: "> 0"
        metric: straight_velocity_gap
        args: {a: shc_lu_T, b: shc_lu}
        check: {above: 0, unit: " m/s"}
      - id: st.tactile_cot_lower.serpenoid
        statement: "COT of Serpenoid (+T) consistently lower than Serpenoid's (% of widths)"
        paper: 100.0
        metric: tactile_cot_lower_share
        args: {base: serpenoid}
        check: {at_least: 90, unit: " %"}
      - id: st.tactile_cot_lower.shc_lu
        statement: "COT of Lateral Undulation SHC (+T) consistently lower than Lateral Undulation SHC's (% of widths)"
        paper: 100.0
        metric: tactile_cot_lower_share
        args: {base: shc_lu}
        check: {at_least: 90, unit: " %"}
      - id: st.shc_T_faster_than_serp_T.shc_lu_T
        statement: "Lateral Undulation SHC (+T) faster than Serpenoid (+T) (mean v difference, m/s)"
        paper: "> 0"
        metric: straight_velocity_gap
        args: {a: shc_lu_T, b: serpenoid_T}
        check: {above: 0, unit: " m/s"}
      - id: st.shc_T_faster_than_serp_T.shc_learned_T
        statement: "Learned SHC (+T) faster than Serpenoid (+T) (mean v difference, m/s)"
        paper: "> 0"
        metric: straight_velocity_gap
        args: {a: shc_learned_T, b: serpenoid_T}
        check: {above: 0, unit: " m/s"}
      - id: st.learned_T_vs_lu_T
        statement: "speed benefit of gait optimisation retained: learned (+T) vs LU (+T) (mean v difference, m/s)"
        paper: "> 0"
        metric: straight_velocity_gap
        args: {a: shc_learned_T, b: shc_lu_T}
        check: {above: 0, unit: " m/s"}
      - id: st.learned_T_fastest
        statement: "learned SHC (+T) fastest of all controllers in most regimes (% of widths)"
        paper: most
        metric: fastest_share
        args: {controller: shc_learned_T}
        check: {above: 50, unit: " %"}
      - id: st.v_rises_with_width
        statement: "forward velocity generally increases with width (min Spearman ρ)"
        paper: "> 0"
        metric: velocity_width_correlation
        check: {above: 0}
      - id: st.cot_narrow_similar.shc_lu_T
        statement: "Lateral Undulation SHC (+T) efficiency similar to Serpenoid (+T) below ≈ 0.45 m (median COT ratio − 1, %)"
        paper: similar
        metric: straight_cot_ratio
        args: {a: shc_lu_T, b: serpenoid_T, widths: below, split: 0.45}
        check: {within: 25, unit: " %"}
      - id: st.cot_narrow_similar.shc_learned_T
        statement: "Learned SHC (+T) efficiency similar to Serpenoid (+T) below ≈ 0.45 m (median COT ratio − 1, %)"
        paper: similar
        metric: straight_cot_ratio
        args: {a: shc_learned_T, b: serpenoid_T, widths: below, split: 0.45}
        check: {within: 25, unit: " %"}
      - id: st.cot_wide_better.shc_lu_T
        statement: "Lateral Undulation SHC (+T) more efficient than Serpenoid (+T) above ≈ 0.45 m (median COT ratio − 1, %)"
        paper: "< 0"
        metric: straight_cot_ratio
        args: {a: shc_lu_T, b: serpenoid_T, widths: above, split: 0.45}
        check: {below: 0, unit: " %"}
      - id: st.cot_wide_better.shc_learned_T
        statement: "Learned SHC (+T) more efficient than Serpenoid (+T) above ≈ 0.45 m (median COT ratio − 1, %)"
        paper: "< 0"
        metric: straight_cot_ratio
        args: {a: shc_learned_T, b: serpenoid_T, widths: above, split: 0.45}
        check: {below: 0, unit: " %"}
      - id: st.lu_T_more_efficient_somewhere
        statement: "LU-SHC (+T) modestly more efficient than learned (+T) in some conditions (% of widths)"
        paper: "> 0"
        metric: cot_lower_share
        args: {a: shc_lu_T, b: shc_learned_T}
        check: {above: 0, unit: " %"}
      - id: st.w030.tactile_forward
        statement: "0.3 m channel: tactile controllers move forward (min v of +T, m/s)"
        paper: "> 0"
        metric: velocity_at_width
        args: {controllers: [serpenoid_T, shc_lu_T, shc_learned_T], width: 0.3, how: min}
        check: {above: 0, unit: " m/s"}
      - id: st.w030.untactile_backward
        statement: "0.3 m channel: unsensorised controllers push backwards (max v, m/s)"
        paper: "< 0"
        metric: velocity_at_width
        args: {controllers: [serpenoid, shc_lu], width: 0.3, how: max}
        check: {below: 0, unit: " m/s"}
      - id: st.w030.shc_T_fastest
        statement: "0.3 m channel: SHC (+T) faster than sensor-free and serpenoid (+T) (margin, m/s)"
        paper: "> 0"
        metric: margin_at_width
        args: {top: [shc_lu_T, shc_learned_T], rest: [serpenoid, serpenoid_T, shc_lu], width: 0.3}
        check: {above: 0, unit: " m/s"}
  - section: "3.3 Uneven channels"
    claims:
      - id: un.n_channels
        statement: "65 uneven channels per controller"
        paper: 65
        metric: n_channels
        check: {abs: 0}
      - id: un.n_valid.serpenoid
        statement: "Serpenoid: valid runs (of 65)"
        paper: 59
        metric: n_valid
        args: {controller: serpenoid}
        check: {abs: 3}
      - id: un.n_valid.serpenoid_T
        statement: "Serpenoid (+T): valid runs (of 65)"
        paper: 65
        metric: n_valid
        args: {controller: serpenoid_T}
        check: {abs: 3}
      - id: un.n_valid.shc_lu
        statement: "Lateral Undulation SHC: valid runs (of 65)"
        paper: 62
        metric: n_valid
        args: {controller: shc_lu}
        check: {abs: 3}
      - id: un.n_valid.shc_lu_T
        statement: "Lateral Undulation SHC (+T): valid runs (of 65)"
        paper: 64
        metric: n_valid
        args: {controller: shc_lu_T}
        check: {abs: 3}
      - id: un.n_valid.shc_learned_T
        statement: "Learned SHC (+T): valid runs (of 65)"
        paper: 62
        metric: n_valid
        args: {controller: shc_learned_T}
        check: {abs: 3}
      - id: un.paired_further.shc_lu
        statement: "LU-SHC (+T) moves further than LU-SHC in 95 % of paired valid channels"
        paper: 95.0
        metric: paired_further
        args: {base: shc_lu}
        check: {abs: 10, unit: " pp"}
      - id: un.paired_further.serpenoid
        statement: "Serpenoid (+T) moves further than serpenoid in 98 % of paired valid channels"
        paper: 98.0
        metric: paired_further
        args: {base: serpenoid}
        check: {abs: 10, unit: " pp"}
      - id: un.serp_T_most_continual
        statement: "Serpenoid (+T) shows continual progress in the most channels (62 %)"
        paper: 62.0
        metric: most_continual
        args: {controller: serpenoid_T}
        check: flag
      - id: un.intermittent.learned_gt_lu_T
        statement: "learned (+T) recovers more often (intermittent 27 %) than LU (+T) (text: 14 %; Table 5: 20 %), pp"
        paper: 13.0  # 27 − 14, the text's intermittent shares
        metric: progress_gap
        args: {a: shc_learned_T, b: shc_lu_T, category: intermittent}
        check: sign
      - id: un.ceased_gt_serp_T.shc_lu_T
        statement: "Lateral Undulation SHC (+T) trapped more often than Serpenoid (+T) (ceased, pp)"
        paper: {table5: [shc_lu_T, ceased_pct], minus: [serpenoid_T, ceased_pct]}
        metric: progress_gap
        args: {a: shc_lu_T, b: serpenoid_T, category: ceased}
        check: sign
      - id: un.ceased_gt_serp_T.shc_learned_T
        statement: "Learned SHC (+T) trapped more often than Serpenoid (+T) (ceased, pp)"
        paper: {table5: [shc_learned_T, ceased_pct], minus: [serpenoid_T, ceased_pct]}
        metric: progress_gap
        args: {a: shc_learned_T, b: serpenoid_T, category: ceased}
        check: sign
      - id: un.untrapped_faster.shc_lu_T
        statement: "when not trapped, Lateral Undulation SHC (+T) swims further than Serpenoid (+T) (mean v of continual runs, difference m/s)"
        paper: "> 0"
        metric: untrapped_velocity_gap
        args: {a: shc_lu_T, b: serpenoid_T}
        check: {above: 0, unit: " m/s"}
      - id: un.untrapped_faster.shc_learned_T
        statement: "when not trapped, Learned SHC (+T) swims further than Serpenoid (+T) (mean v of continual runs, difference m/s)"
        paper: "> 0"
        metric: untrapped_velocity_gap
        args: {a: shc_learned_T, b: serpenoid_T}
        check: {above: 0, unit: " m/s"}
      - id: un.untrapped_learned_best
        statement: "learned SHC (+T) gives the greatest progress when not trapped (mean v of continual runs, m/s)"
        paper: greatest
        metric: untrapped_best
        args: {controller: shc_learned_T}
        check: flag
      - id: un.shc_T_variable
        statement: "SHC (+T) controllers vary more than Serpenoid (+T) (min SD ratio of v)"
        paper: "> 1"
        metric: sd_ratio
        args: {controllers: [shc_lu_T, shc_learned_T], reference: serpenoid_T}
        check: {above: 1}
      - id: un.shc_T_max_progress
        statement: "SHC (+T) achieve greater maximal progress than Serpenoid (+T) (min ratio of max v)"
        paper: "> 1"
        metric: max_velocity_ratio
        args: {controllers: [shc_lu_T, shc_learned_T], reference: serpenoid_T}
        check: {above: 1}
      - id: un.kw.v_avg
        statement: "Kruskal–Wallis on mean velocity: p = 2.7e-30"
        paper: 2.7e-30
        metric: kruskal_p
        args: {value: v_avg}
        check: pval
      - id: un.v.learned_T_vs_serp_T
        statement: "learned SHC (+T) 28.8 % faster than Serpenoid (+T) on average"
        paper: 28.8
        metric: mean_velocity_change
        args: {controllers: [shc_learned_T], reference: serpenoid_T}
        check: {sign: 10}
      - id: un.dunn.v.learned_T~serpenoid_T
        statement: "Dunn–Šidák velocity, learned (+T) faster than Serpenoid (+T): p = 0.014"
        paper: 0.014
        metric: dunn_p
        args: {value: v_avg, a: shc_learned_T, b: serpenoid_T, direction: 1}
        check: pval
      - id: un.dunn.v.learned_T~lu_T
        statement: "Dunn–Šidák velocity, learned (+T) similar to LU (+T): p = 0.31"
        paper: 0.31
        metric: dunn_p
        args: {value: v_avg, a: shc_learned_T, b: shc_lu_T, direction: null}
        check: pval
      - id: un.v.learned_T_vs_lu_T
        statement: "learned (+T) slightly higher mean velocity than LU (+T) (%)"
        paper: "> 0"
        metric: mean_velocity_change
        args: {controllers: [shc_learned_T], reference: shc_lu_T}
        check: {above: 0, unit: " %"}
      - id: un.v.learned_T_lower_sd
        statement: "learned (+T) lower variance than LU (+T) (SD ratio of v)"
        paper: "< 1"
        metric: sd_ratio
        args: {controllers: [shc_learned_T], reference: shc_lu_T}
        check: {below: 1}
      - id: un.kw.cot
        statement: "Kruskal–Wallis on COT: p = 6.8e-38"
        paper: 6.8e-38
        metric: kruskal_p
        args: {value: cot}
        check: pval
      - id: un.dunn.cot.shc_learned_T~shc_lu
        statement: "Dunn–Šidák COT, learned (+T) more efficient than LU-SHC: p = 9.0e-8"
        paper: 9.0e-08
        metric: dunn_p
        args: {value: cot, a: shc_learned_T, b: shc_lu, direction: -1}
        check: pval
      - id: un.dunn.cot.shc_lu_T~shc_lu
        statement: "Dunn–Šidák COT, LU (+T) more efficient than LU-SHC: p = 2.3e-8"
        paper: 2.3e-08
        metric: dunn_p
        args: {value: cot, a: shc_lu_T, b: shc_lu, direction: -1}
        check: pval
      - id: un.dunn.cot.shc_learned_T~shc_lu_T
        statement: "Dunn–Šidák COT, learned (+T) similar to LU (+T): p > 0.999"
        paper: 0.999
        metric: dunn_p
        args: {value: cot, a: shc_learned_T, b: shc_lu_T, direction: null}
        check: pval
      - id: un.dunn.cot.serpenoid_T~shc_learned_T
        statement: "Dunn–Šidák COT, Serpenoid (+T) more efficient than learned (+T): p = 6.9e-4"
        paper: 0.00069
        metric: dunn_p
        args: {value: cot, a: serpenoid_T, b: shc_learned_T, direction: -1}
        check: pval
      - id: un.dunn.cot.serpenoid_T~shc_lu_T
        statement: "Dunn–Šidák COT, Serpenoid (+T) more efficient than LU (+T): p = 1.8e-4"
        paper: 0.00018
        metric: dunn_p
        args: {value: cot, a: serpenoid_T, b: shc_lu_T, direction: -1}
        check: pval
  - section: "Table 5 Uneven channels"
    claims:
      - id: t5.continual_pct.serpenoid
        statement: "Serpenoid: progress continual (%)"
        paper: {table5: [serpenoid, continual_pct]}
        metric: progress_percentage
        args: {controller: serpenoid, category: continual}
        check: {abs: 10, unit: " pp"}
      - id: t5.intermittent_pct.serpenoid
        statement: "Serpenoid: progress intermittent (%)"
        paper: {table5: [serpenoid, intermittent_pct]}
        metric: progress_percentage
        args: {controller: serpenoid, category: intermittent}
        check: {abs: 10, unit: " pp"}
      - id: t5.ceased_pct.serpenoid
        statement: "Serpenoid: progress ceased (%)"
        paper: {table5: [serpenoid, ceased_pct]}
        metric: progress_percentage
        args: {controller: serpenoid, category: ceased}
        check: {abs: 10, unit: " pp"}
      - id: t5.cot_lower.serpenoid
        statement: "Serpenoid: COT 95 % BCa CI lower"
        paper: {table5: [serpenoid, cot_lower]}
        metric: bca_bound
        args: {value: cot, controller: serpenoid, bound: lower}
        check: {rel: 0.2}
      - id: t5.cot_upper.serpenoid
        statement: "Serpenoid: COT 95 % BCa CI upper"
        paper: {table5: [serpenoid, cot_upper]}
        metric: bca_bound
        args: {value: cot, controller: serpenoid, bound: upper}
        check: {rel: 0.2}
      - id: t5.v_lower.serpenoid
        statement: "Serpenoid: velocity 95 % BCa CI lower (m/s)"
        paper: {table5: [serpenoid, v_lower]}
        metric: bca_bound
        args: {value: v_avg, controller: serpenoid, bound: lower}
        check: {rel: 0.2}
      - id: t5.v_upper.serpenoid
        statement: "Serpenoid: velocity 95 % BCa CI upper (m/s)"
        paper: {table5: [serpenoid, v_upper]}
        metric: bca_bound
        args: {value: v_avg, controller: serpenoid, bound: upper}
        check: {rel: 0.2}
      - id: t5.continual_pct.serpenoid_T
        statement: "Serpenoid (+T): progress continual (%)"
        paper: {table5: [serpenoid_T, continual_pct]}
        metric: progress_percentage
        args: {controller: serpenoid_T, category: continual}
        check: {abs: 10, unit: " pp"}
      - id: t5.intermittent_pct.serpenoid_T
        statement: "Serpenoid (+T): progress intermittent (%)"
        paper: {table5: [serpenoid_T, intermittent_pct]}
        metric: progress_percentage
        args: {controller: serpenoid_T, category: intermittent}
        check: {abs: 10, unit: " pp"}
      - id: t5.ceased_pct.serpenoid_T
        statement: "Serpenoid (+T): progress ceased (%)"
        paper: {table5: [serpenoid_T, ceased_pct]}
        metric: progress_percentage
        args: {controller: serpenoid_T, category: ceased}
        check: {abs: 10, unit: " pp"}
      - id: t5.cot_lower.serpenoid_T
        statement: "Serpenoid (+T): COT 95 % BCa CI lower"
        paper: {table5: [serpenoid_T, cot_lower]}
        metric: bca_bound
        args: {value: cot, controller: serpenoid_T, bound: lower}
        check: {rel: 0.2}
      - id: t5.cot_upper.serpenoid_T
        statement: "Serpenoid (+T): COT 95 % BCa CI upper"
        paper: {table5: [serpenoid_T, cot_upper]}
        metric: bca_bound
        args: {value: cot, controller: serpenoid_T, bound: upper}
        check: {rel: 0.2}
      - id: t5.v_lower.serpenoid_T
        statement: "Serpenoid (+T): velocity 95 % BCa CI lower (m/s)"
        paper: {table5: [serpenoid_T, v_lower]}
        metric: bca_bound
        args: {value: v_avg, controller: serpenoid_T, bound: lower}
        check: {rel: 0.2}
      - id: t5.v_upper.serpenoid_T
        statement: "Serpenoid (+T): velocity 95 % BCa CI upper (m/s)"
        paper: {table5: [serpenoid_T, v_upper]}
        metric: bca_bound
        args: {value: v_avg, controller: serpenoid_T, bound: upper}
        check: {rel: 0.2}
      - id: t5.continual_pct.shc_lu
        statement: "Lateral Undulation SHC: progress continual (%)"
        paper: {table5: [shc_lu, continual_pct]}
        metric: progress_percentage
        args: {controller: shc_lu, category: continual}
        check: {abs: 10, unit: " pp"}
      - id: t5.intermittent_pct.shc_lu
        statement: "Lateral Undulation SHC: progress intermittent (%)"
        paper: {table5: [shc_lu, intermittent_pct]}
        metric: progress_percentage
        args: {controller: shc_lu, category: intermittent}
        check: {abs: 10, unit: " pp"}
      - id: t5.ceased_pct.shc_lu
        statement: "Lateral Undulation SHC: progress ceased (%)"
        paper: {table5: [shc_lu, ceased_pct]}
        metric: progress_percentage
        args: {controller: shc_lu, category: ceased}
        check: {abs: 10, unit: " pp"}
      - id: t5.cot_lower.shc_lu
        statement: "Lateral Undulation SHC: COT 95 % BCa CI lower"
        paper: {table5: [shc_lu, cot_lower]}
        metric: bca_bound
        args: {value: cot, controller: shc_lu, bound: lower}
        check: {rel: 0.2}
      - id: t5.cot_upper.shc_lu
        statement: "Lateral Undulation SHC: COT 95 % BCa CI upper"
        paper: {table5: [shc_lu, cot_upper]}
        metric: bca_bound
        args: {value: cot, controller: shc_lu, bound: upper}
        check: {rel: 0.2}
      - id: t5.v_lower.shc_lu
        statement: "Lateral Undulation SHC: velocity 95 % BCa CI lower (m/s)"
        paper: {table5: [shc_lu, v_lower]}
        metric: bca_bound
        args: {value: v_avg, controller: shc_lu, bound: lower}
        check: {rel: 0.2}
      - id: t5.v_upper.shc_lu
        statement: "Lateral Undulation SHC: velocity 95 % BCa CI upper (m/s)"
        paper: {table5: [shc_lu, v_upper]}
        metric: bca_bound
        args: {value: v_avg, controller: shc_lu, bound: upper}
        check: {rel: 0.2}
      - id: t5.continual_pct.shc_lu_T
        statement: "Lateral Undulation SHC (+T): progress continual (%)"
        paper: {table5: [shc_lu_T, continual_pct]}
        metric: progress_percentage
        args: {controller: shc_lu_T, category: continual}
        check: {abs: 10, unit: " pp"}
      - id: t5.intermittent_pct.shc_lu_T
        statement: "Lateral Undulation SHC (+T): progress intermittent (%)"
        paper: {table5: [shc_lu_T, intermittent_pct]}
        metric: progress_percentage
        args: {controller: shc_lu_T, category: intermittent}
        check: {abs: 10, unit: " pp"}
      - id: t5.ceased_pct.shc_lu_T
        statement: "Lateral Undulation SHC (+T): progress ceased (%)"
        paper: {table5: [shc_lu_T, ceased_pct]}
        metric: progress_percentage
        args: {controller: shc_lu_T, category: ceased}
        check: {abs: 10, unit: " pp"}
      - id: t5.cot_lower.shc_lu_T
        statement: "Lateral Undulation SHC (+T): COT 95 % BCa CI lower"
        paper: {table5: [shc_lu_T, cot_lower]}
        metric: bca_bound
        args: {value: cot, controller: shc_lu_T, bound: lower}
        check: {rel: 0.2}
      - id: t5.cot_upper.shc_lu_T
        statement: "Lateral Undulation SHC (+T): COT 95 % BCa CI upper"
        paper: {table5: [shc_lu_T, cot_upper]}
        metric: bca_bound
        args: {value: cot, controller: shc_lu_T, bound: upper}
        check: {rel: 0.2}
      - id: t5.v_lower.shc_lu_T
        statement: "Lateral Undulation SHC (+T): velocity 95 % BCa CI lower (m/s)"
        paper: {table5: [shc_lu_T, v_lower]}
        metric: bca_bound
        args: {value: v_avg, controller: shc_lu_T, bound: lower}
        check: {rel: 0.2}
      - id: t5.v_upper.shc_lu_T
        statement: "Lateral Undulation SHC (+T): velocity 95 % BCa CI upper (m/s)"
        paper: {table5: [shc_lu_T, v_upper]}
        metric: bca_bound
        args: {value: v_avg, controller: shc_lu_T, bound: upper}
        check: {rel: 0.2}
      - id: t5.continual_pct.shc_learned_T
        statement: "Learned SHC (+T): progress continual (%)"
        paper: {table5: [shc_learned_T, continual_pct]}
        metric: progress_percentage
        args: {controller: shc_learned_T, category: continual}
        check: {abs: 10, unit: " pp"}
      - id: t5.intermittent_pct.shc_learned_T
        statement: "Learned SHC (+T): progress intermittent (%)"
        paper: {table5: [shc_learned_T, intermittent_pct]}
        metric: progress_percentage
        args: {controller: shc_learned_T, category: intermittent}
        check: {abs: 10, unit: " pp"}
      - id: t5.ceased_pct.shc_learned_T
        statement: "Learned SHC (+T): progress ceased (%)"
        paper: {table5: [shc_learned_T, ceased_pct]}
        metric: progress_percentage
        args: {controller: shc_learned_T, category: ceased}
        check: {abs: 10, unit: " pp"}
      - id: t5.cot_lower.shc_learned_T
        statement: "Learned SHC (+T): COT 95 % BCa CI lower"
        paper: {table5: [shc_learned_T, cot_lower]}
        metric: bca_bound
        args: {value: cot, controller: shc_learned_T, bound: lower}
        check: {rel: 0.2}
      - id: t5.cot_upper.shc_learned_T
        statement: "Learned SHC (+T): COT 95 % BCa CI upper"
        paper: {table5: [shc_learned_T, cot_upper]}
        metric: bca_bound
        args: {value: cot, controller: shc_learned_T, bound: upper}
        check: {rel: 0.2}
      - id: t5.v_lower.shc_learned_T
        statement: "Learned SHC (+T): velocity 95 % BCa CI lower (m/s)"
        paper: {table5: [shc_learned_T, v_lower]}
        metric: bca_bound
        args: {value: v_avg, controller: shc_learned_T, bound: lower}
        check: {rel: 0.2}
      - id: t5.v_upper.shc_learned_T
        statement: "Learned SHC (+T): velocity 95 % BCa CI upper (m/s)"
        paper: {table5: [shc_learned_T, v_upper]}
        metric: bca_bound
        args: {value: v_avg, controller: shc_learned_T, bound: upper}
        check: {rel: 0.2}
  - section: "4 Discussion"
    claims:
      - id: disc.learned_12pct
        statement: "gait optimisation: 12 % speed increase in open water (learned vs LU)"
        paper: 12.0
        metric: percent_change
        args: {a: shc_learned, b: shc_lu, column: v_avg}
        check: {sign: 5}
      - id: disc.proportional
        statement: "weights relate proportionally to joint amplitudes: anguilliform/LU amplitude ratio vs g(i, n) (max |diff|, pp)"
        paper: "≈ g"
        metric: anguilliform_proportional
        check: {below: 5, unit: " pp"}
      - id: disc.width_min
        statement: "uneven channels ≥ 1.7 robot widths wide (by the generator's W_min rule)"
        paper: 1.7
        metric: width_ratio
        args: {how: min}
        check: {rel: 0.05}
      - id: disc.width_max
        statement: "uneven channels ≤ 2.8 robot widths wide"
        paper: 2.8
        metric: width_ratio
        args: {how: max}
        check: {rel: 0.05}
      - id: disc.wander
        statement: "centre line wanders up to 3 robot widths over one robot length (§2.3.3: 1.6–3.0; the high end)"
        paper: 3.0
        metric: lateral_wander
        args: {how: max}
        check: {rel: 0.2}
      - id: disc.wander_low
        statement: "centre line shifts laterally up to 1.6–3.0 robot widths over one robot length, depending on the channel (§2.3.3; the low end: the least-wandering channel's largest shift)"
        paper: 1.6
        metric: lateral_wander
        args: {how: min}
        check: {rel: 0.2}
      - id: disc.serp_T_v_min
        statement: "Serpenoid (+T) velocity range low end 0.037 m/s"
        paper: 0.037
        metric: uneven_extreme
        args: {controller: serpenoid_T, column: v_avg, how: min}
        check: {rel: 0.2}
      - id: disc.serp_T_v_max
        statement: "Serpenoid (+T) velocity range high end 0.10 m/s"
        paper: 0.1
        metric: uneven_extreme
        args: {controller: serpenoid_T, column: v_avg, how: max}
        check: {rel: 0.2}
      - id: disc.serp_T_cot_min
        statement: "Serpenoid (+T) COT range low end 0.56"
        paper: 0.56
        metric: uneven_extreme
        args: {controller: serpenoid_T, column: cot, how: min}
        check: {rel: 0.2}
      - id: disc.serp_T_cot_max
        statement: "Serpenoid (+T) COT range high end 2.4"
        paper: 2.4
        metric: uneven_extreme
        args: {controller: serpenoid_T, column: cot, how: max}
        check: {rel: 0.2}
      - id: disc.shc_T_25_3pct
        statement: "tactile SHC improves mean velocity by 25.3 % over Serpenoid (+T) (read as LU (+T) and learned (+T) runs pooled)"
        paper: 25.3
        metric: mean_velocity_change
        args: {controllers: [shc_lu_T, shc_learned_T], reference: serpenoid_T}
        check: {sign: 10}
