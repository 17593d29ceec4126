# Calibrated profile with the mechanism: the built-in literature defaults
# (config/ornithopter.yaml) run through the 4-bar/5-bar linkage (kinematics.mode: linkage)
# instead of the harmonic law, with the constants the paper does not print, the dynamic-stall
# lag and the linkage's free geometry identified against its claims (config/claims.yaml);
# bounds and their sources: docs/parameters.md; results: docs/validation.md.
# Full-grid scorecard: 41 of 55 claims pass, distance to the paper's numbers 1.645: the most
# of any profile with the crank turning forward. Its linkage's unequal strokes give the mean Fz at α0 = 0 that moves with
# A1, V and Ω, which no harmonic profile can, at a nominal mean Fz of −0.007 N; its
# mechanism departs 13 % from the harmonic law at the nominal design, against the paper's
# "about 4 %" (fig12_linkage_near_harmonic).
# Fails: fig12_linkage_near_harmonic, fig13_stall_part_of_cycle, fig14_eta_interior_optimum, fig15_fx_negative_below_3hz, fig15_fx_rise_then_fall, fig16_best_a1_25_30, fig17_power_falls, fig17_fz_contrasts_fx, fig19_best_fx_180, table3_thrust_higher, fig22_fold_power_10_percent, fig23_fz_rises_a2_above_a1, fig23_fz_rise_matches_fx_fall, fig23_fz_peak_08_rad
# Searches: from lkr.yaml (the profile at the end of docs/validation/calibrate_linkage_refine.log,
# 39 of 55), 1824 evaluations, 56 generations, 2709 s, to 40; then 2816 evaluations, 87
# generations, 2313 s, to 41 (two threads, full grids; logs:
# docs/validation/calibrate_linkage_continued.log and
# docs/validation/calibrate_linkage_continued_refine.log).
# Produced by: ornithopter calibrate lkr.yaml --dynamic-stall --linkage --bound aero.stall_angle_deg=8:15 --radius 0.25 --threads 2 --full-grid --population 32 --max-evals 12000 --max-seconds 2700 --seed 31 --out lkc.yaml --path-csv lkc.csv
# then: ornithopter calibrate lkc.yaml --dynamic-stall --linkage --bound aero.stall_angle_deg=8:15 --radius 0.1 --threads 2 --full-grid --population 32 --max-evals 12000 --max-seconds 2300 --seed 32 --out config/paper_linkage.yaml --path-csv lkc2.csv
/**:
  ros__parameters:
    aero:
      stall_angle_deg: 14.5   # literature 12, bounds [8, 25]
      cl_stall: 1.196   # literature 0.8, bounds [0.5, 1.2]
      cd0: 0.02274   # literature 0.02, bounds [0.008, 0.05]
      cd_stall: 0.09857   # literature 0.05, bounds [0, 0.15]
      cd_max: 1.645   # literature 2, bounds [1.2, 2]
      lift_slope_per_rad: 4.383   # literature 4.5, bounds [3.5, 6.2832]
      separation_lag_chords: 3.506   # literature 0, bounds [0, 4]
    wing:
      torsional_inertia_kgm: 0.00006376   # literature 0.0001, bounds [0.00002, 0.0006]
      torsion_damping_ratio: 0.1272   # literature 0.05, bounds [0.01, 0.15]
    body:
      drag_area_m2: 0.00461   # literature 0.003, bounds [0.001, 0.006]
    linkage:
      ground_offset_e_m: 0.005057   # literature 0.024, bounds [0, 0.05]
      ground_offset_h_m: 0.07841   # literature 0.07, bounds [0.03, 0.12]
      rocker_inner_m: 0.03199   # literature 0.02, bounds [0.01, 0.04]
      rocker_outer_m: 0.1287   # literature 0.074, bounds [0.03, 0.15]
      rocker_outer_angle_deg: -81.96   # literature -71.075355584, bounds [-120, -20]
    kinematics:
      mode: linkage   # the search's setting (its scorecard was made at it)
