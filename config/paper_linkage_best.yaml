# Calibrated profile that passes the most claims: the built-in literature defaults
# (config/ornithopter.yaml) run through the 4-bar/5-bar linkage (kinematics.mode: linkage) with
# the crank turning in reverse (linkage.crank_direction: reverse), and with the constants the
# paper does not print, the dynamic-stall lag and the linkage's free geometry identified
# against its claims (config/claims.yaml); bounds and their sources: docs/parameters.md;
# results: docs/validation.md, "44 of 55".
# Full-grid scorecard: 44 of 55 claims pass (80 %), distance to the paper's numbers 1.207.
# Against config/paper_linkage_reverse.yaml (43) it passes fig22_fold_fx_not_improved and
# fig23_best_a2_04_06_rad and fails fig13_fz_zero: the nominal mean Fz is −0.026 N (band
# ±0.01 N). Its mechanism departs 3.1 % from the harmonic law at the nominal design.
# Fails: fig13_fz_zero, fig13_stall_part_of_cycle, fig14_eta_interior_optimum, fig15_fx_negative_below_3hz, fig16_best_a1_25_30, fig17_power_falls, fig19_best_fx_180, fig19_best_fz_180, table3_thrust_higher, fig22_fold_power_10_percent, fig23_fz_peak_08_rad
# Start q43.yaml: an evaluation of the search in docs/validation/calibrate_reverse_require_power.log
# with wing.torsional_inertia_kgm lowered to 5.426e-05 (43 of 55; its values are in
# docs/validation.md, "44 of 55"); its 43 claims and fig13_fz_zero were required (the profile fails the
# latter; log: docs/validation/calibrate_reverse_fold_fz.log).
# Search: 1216 evaluations, 37 generations, 2417 s.
# Produced by: ornithopter calibrate q43.yaml --dynamic-stall --linkage --bound aero.stall_angle_deg=8:15 --radius 0.05 --threads 1 --full-grid --population 32 --max-evals 12000 --max-seconds 2400 --seed 74 --out paper_linkage_best.yaml --path-csv path.csv --require fig12_linkage_near_harmonic --require fig13_fx_positive --require fig13_fx_twice_f --require fig13_tip_alpha_30 --require fig13_twist_lags_90 --require fig13_twist_opposite_alpha --require fig13_alpha_lags_gamma_90 --require fig13_fx_negative_intervals --require fig13_pitch_moment_like_fz --require fig14_fx_interior_optimum --require fig14_power_rises --require fig14_fz_slight --require fig15_eta_peak_4hz --require fig15_eta_about_03 --require fig15_power_rises --require fig15_fx_rise_then_fall --require fig16_little_thrust_small_a1 --require fig16_power_second_order --require fig16_fz_falls_a1_above_a2 --require fig17_best_eta_a2_40 --require fig17_fz_contrasts_fx --require fig17_a1_more_sensitive_than_a2 --require fig18_eta_improves_with_v --require fig18_fx_improves_with_v --require fig18_fx_declines_above_9 --require fig18_fz_falls_with_v --require fig19_best_eta_180 --require sec43_one_section_stalls_more --require fig20_fz_rises --require fig20_best_eta_2deg --require fig20_fx_falls_slightly --require table3_eta_042 --require table3_gain_8_percent --require abstract_gain_15_percent --require abstract_sensitivity_ranking --require fig22_fold_fx_not_improved --require fig22_fold_improves_eta --require fig22_fold_eta_gain_10_percent --require fig22_fold_power_lower --require fig23_active_outer_improves_eta --require fig23_fz_rises_a2_above_a1 --require fig23_fx_falls_a2_above_a1 --require fig23_fz_rise_matches_fx_fall --require fig13_fz_zero
/**:
  ros__parameters:
    aero:
      stall_angle_deg: 14.81   # literature 12, bounds [8, 25]
      cl_stall: 1.078   # literature 0.8, bounds [0.5, 1.2]
      cd0: 0.01905   # literature 0.02, bounds [0.008, 0.05]
      cd_stall: 0.08103   # literature 0.05, bounds [0, 0.15]
      cd_max: 1.494   # literature 2, bounds [1.2, 2]
      lift_slope_per_rad: 3.781   # literature 4.5, bounds [3.5, 6.2832]
      separation_lag_chords: 2.929   # literature 0, bounds [0, 4]
    wing:
      torsional_inertia_kgm: 0.00005738   # literature 0.0001, bounds [0.00002, 0.0006]
      torsion_damping_ratio: 0.1182   # literature 0.05, bounds [0.01, 0.15]
    body:
      drag_area_m2: 0.00479   # literature 0.003, bounds [0.001, 0.006]
    linkage:
      ground_offset_e_m: 0.02858   # literature 0.024, bounds [0, 0.05]
      ground_offset_h_m: 0.1121   # literature 0.07, bounds [0.03, 0.12]
      rocker_inner_m: 0.01946   # literature 0.02, bounds [0.01, 0.04]
      rocker_outer_m: 0.1295   # literature 0.074, bounds [0.03, 0.15]
      rocker_outer_angle_deg: -67.94   # literature -71.075355584, bounds [-120, -20]
      crank_direction: reverse   # the search's setting (its scorecard was made at it)
    kinematics:
      mode: linkage   # the search's setting (its scorecard was made at it)
