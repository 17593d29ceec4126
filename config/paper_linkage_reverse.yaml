# Calibrated profile with the mechanism turned back: the built-in literature defaults
# (config/ornithopter.yaml) run through the 4-bar/5-bar linkage (kinematics.mode: linkage)
# with the crank turning in reverse (linkage.crank_direction: reverse, a sense of rotation the
# paper does not give), and with the constants the paper does not print, the dynamic-stall
# lag and the linkage's free geometry identified against its claims (config/claims.yaml);
# bounds and their sources: docs/parameters.md; results: docs/validation.md, "The crank's
# sense of rotation".
# Full-grid scorecard: 43 of 55 claims pass (78 %), distance to the paper's numbers 1.394: the
# most of any profile with the nominal mean Fz inside ±0.01 N (config/paper_linkage_best.yaml,
# a neighbour, passes 44 at −0.026 N). Its mechanism departs 4.3 % from the harmonic law at the nominal design
# (the paper: "about 4 %"); its reversed strokes give a mean Fz at α0 = 0 that falls with A1
# and V and rises with A2 as in the paper, at a nominal mean Fz of −0.0099 N, at the edge of
# fig13_fz_zero's 0.01 N.
# Fails: fig13_stall_part_of_cycle, fig14_eta_interior_optimum, fig15_fx_negative_below_3hz, fig16_best_a1_25_30, fig17_power_falls, fig19_best_fx_180, fig19_best_fz_180, table3_thrust_higher, fig22_fold_fx_not_improved, fig22_fold_power_10_percent, fig23_best_a2_04_06_rad, fig23_fz_peak_08_rad
# Searches: from req21r.yaml (the profile at the end of docs/validation/calibrate_linkage_required.log
# with linkage.crank_direction: reverse, 38 of 55), 1600 evaluations, 49 generations, 3624 s,
# to 42 (one thread, full grids; log: docs/validation/calibrate_linkage_reverse_4_percent.log);
# then aero.cd0 0.01607 -> 0.017 by hand (43: the best η over f comes inside fig15_eta_about_03's
# 0.4). A refinement from there (640 evaluations, 1326 s, log:
# docs/validation/calibrate_linkage_reverse_refine.log) found five more 43s and none above; its
# best by distance (1.377) puts the nominal mean Fz at −0.009997 N, 3e-6 N inside the band, so
# this profile keeps the refinement's start.
# Produced by: ornithopter calibrate req21r.yaml --dynamic-stall --linkage --bound aero.stall_angle_deg=8:15 --radius 0.25 --threads 1 --full-grid --population 32 --max-evals 12000 --max-seconds 3600 --seed 52 --out rev2.yaml --path-csv rev2.csv
# then: --set aero.cd0=0.017 on its profile.
/**:
  ros__parameters:
    aero:
      stall_angle_deg: 14.75   # literature 12, bounds [8, 25]
      cl_stall: 1.009   # literature 0.8, bounds [0.5, 1.2]
      cd0: 0.017   # literature 0.02, bounds [0.008, 0.05]
      cd_stall: 0.06001   # literature 0.05, bounds [0, 0.15]
      cd_max: 1.432   # literature 2, bounds [1.2, 2]
      lift_slope_per_rad: 3.862   # literature 4.5, bounds [3.5, 6.2832]
      separation_lag_chords: 2.973   # literature 0, bounds [0, 4]
    wing:
      torsional_inertia_kgm: 0.00004979   # literature 0.0001, bounds [0.00002, 0.0006]
      torsion_damping_ratio: 0.1229   # literature 0.05, bounds [0.01, 0.15]
    body:
      drag_area_m2: 0.005074   # literature 0.003, bounds [0.001, 0.006]
    linkage:
      ground_offset_e_m: 0.02565   # literature 0.024, bounds [0, 0.05]
      ground_offset_h_m: 0.1121   # literature 0.07, bounds [0.03, 0.12]
      rocker_inner_m: 0.01835   # literature 0.02, bounds [0.01, 0.04]
      rocker_outer_m: 0.1281   # literature 0.074, bounds [0.03, 0.15]
      rocker_outer_angle_deg: -81.18   # literature -71.075355584, bounds [-120, -20]
      crank_direction: reverse   # the search's setting (its scorecard was made at it)
    kinematics:
      mode: linkage   # the search's setting (its scorecard was made at it)
