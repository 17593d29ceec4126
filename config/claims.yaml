# Claims catalogue: every checkable claim of the paper's section 4 (Figs. 12-23, Table 3) and
# of its abstract, one entry per claim. `ornithopter study claims` runs the studies below and
# evaluates each claim's predicate; docs/validation.md explains the readings.
#
# studies: `cycle` = one design run to its steady cycle and measured over that cycle
#          (means, Fx harmonics, tip angle of attack and twist, phases, stalled fraction);
#          `sweep` = one key over a grid (`values` full, `quick` the reduced CI grid), each
#          point run to its steady cycle (a point with no steady cycle is left out).
#          `set` overrides go before the user's `--set`, like `study table2`.
# claims:  `study` names the study the predicate reads (a `ref` may name another);
#          `paper` quotes the paper; `reading` says how the words became a predicate.
# predicates (margin > 0 passes; the margin is in units of `scale`):
#   value     {metric, at?, lo?, hi?}      the metric (at the sweep point `at`) in [lo, hi]
#   peak      {metric, lo?, hi?, interior?, min_spread?}
#                                          the sweep's arg-max (refined by a parabola through
#                                          the best point and its neighbours) in [lo, hi]; with
#                                          interior the best grid point is not an end point;
#                                          with min_spread the metric spans at least that much
#                                          over the sweep (a flat curve has no peak to place)
#   trend     {metric, increasing, over?}  strictly monotonic over the grid points in `over`
#   crossing  {metric, lo, hi}             the first point is negative and the first change to
#                                          positive (linear interpolation) lies in [lo, hi]
#   relative  {a, b, lo?, hi?}             (a − b)/b in [lo, hi], b > 0 required
#   greater   {a, b}                       a > b
#   contrast  {a, b, min_spread}           a and b anticorrelated over the sweep (Pearson
#                                          r ≤ −0.5) and a spans at least min_spread
#   ranking   {metric, order, min_rho}     sensitivity of each study = spread of the metric
#                                          over it / relative width of its range; Spearman
#                                          ρ between that ranking and `order` ≥ min_rho
#   refs: {study?, metric, at? | stat: max|min|absmax|spread|rise|fall|at_best, over?,
#          best_of?, plus?}
# `target` (optional) is the paper's number for the predicate's quantity: the calibration's
# distance term is the RMS of (ours − target)/scale over the claims that have one.
#
# cycle metrics: mean_fx_n mean_fz_n p_flap_w efficiency peak_alpha_tip_deg
#   peak_twist_tip_deg fx_2f_dominance (A2f − max of A1f, A3f, A4f)/A2f
#   twist_gamma_lag_deg |phase of the tip twist − phase of γ1| (first harmonic)
#   twist_alpha_lag_deg |phase of the tip twist − phase of the tip α| (first harmonic)
#   alpha_gamma_lag_deg |phase of the tip α − phase of γ1| (first harmonic)
#   stall_fraction_tip  part of the cycle with the tip's flow separated (attached fraction
#                       below ½: |α_tip| above aero.stall_angle_deg when quasi-steady)
#   fx_negative_fraction part of the cycle with the net Fx(t) below zero
#   my_fz_abs_correlation |Pearson r| of the pitch moment My(t) and Fz(t) over the cycle
#   linkage_harmonic_error max over a crank turn of |γ_link − γ_harm|/A, the larger of γ1
#                       and γ2, for the linkage the model synthesises for the design (whichever
#                       kinematics.mode runs)
# sweep metrics: mean_fx_n mean_fz_n p_flap_w efficiency

studies:
  - name: nominal
    kind: cycle
  - name: single_section
    kind: cycle
    set:
      - kinematics.amplitude_outer_deg=0
  - name: table3
    kind: cycle
    set:
      - wing.torsional_stiffness_nm2=0.05
      - kinematics.amplitude_inner_deg=30
      - kinematics.amplitude_outer_deg=35
      - flight.speed_mps=8
      - kinematics.phase_deg=180
      - flight.incidence_deg=0
  - name: fig14_torsional_stiffness
    kind: sweep
    key: wing.torsional_stiffness_nm2
    values: "0.05:1:0.095"
    quick: "0.05,0.145,0.24,0.43,0.62,1"
  - name: fig15_frequency
    kind: sweep
    key: kinematics.frequency_hz
    values: "2:8:0.6"
    quick: "2,2.6,3.2,3.8,4.4,5.6,8"
  - name: fig16_amplitude_inner
    kind: sweep
    key: kinematics.amplitude_inner_deg
    values: "15:60:4.5"
    quick: "15,24,28.5,33,42,60"
  - name: fig17_amplitude_outer
    kind: sweep
    key: kinematics.amplitude_outer_deg
    values: "15:60:4.5"
    quick: "15,28.5,37.5,42,46.5,60"
  - name: fig18_speed
    kind: sweep
    key: flight.speed_mps
    values: "2:10:0.8"
    quick: "2,4.4,6.8,8.4,9.2,10"
  - name: fig19_phase
    kind: sweep
    key: kinematics.phase_deg
    values: "120:240:12"
    quick: "120,156,168,180,192,204,240"
  - name: fig20_incidence
    kind: sweep
    key: flight.incidence_deg
    values: "0:10:1"
    quick: "0,1,2,3,5,10"
  - name: fig22_fold_welded
    kind: sweep
    key: kinematics.fold_deg
    values: "0:50:5"
    quick: "0,10,20,30,50"
    set:
      - kinematics.amplitude_outer_deg=0
  - name: fig23_amplitude_outer_active
    kind: sweep
    key: kinematics.amplitude_outer_deg
    values: "0:60:6"
    quick: "0,18,24,30,36,48,60"

claims:
  # ---- Section 4.1, Fig. 12: the mechanism against the harmonic law ----
  - id: fig12_linkage_near_harmonic
    figure: Fig. 12
    study: nominal
    paper: "This difference, and in particular the approximation of the flapping angle to be completely harmonic, caused a relative error about 4%"
    reading: "the mechanism synthesised for the nominal design departs from the harmonic law by max |γ_link − γ_harm|/A in [2 %, 6 %] (the larger of γ1 and γ2)"
    predicate: {kind: value, metric: linkage_harmonic_error, lo: 0.02, hi: 0.06, scale: 0.01}
    target: 0.04

  # ---- Fig. 13: the nominal design (V 6 m/s, f 6 Hz, A1 = A2 = 30°, Ω 180°, α0 0) ----
  - id: fig13_fz_zero
    figure: Fig. 13
    study: nominal
    paper: "the average vertical force F_z is zero, since the wing incidence angle is zero"
    reading: "|mean Fz| ≤ 0.01 N"
    predicate: {kind: value, metric: mean_fz_n, lo: -0.01, hi: 0.01, scale: 0.01}
  - id: fig13_fx_positive
    figure: Fig. 13
    study: nominal
    paper: "the horizontal force F_x indicates a positive average value"
    reading: "mean Fx > 0"
    predicate: {kind: value, metric: mean_fx_n, lo: 0.0, scale: 0.1}
  - id: fig13_fx_twice_f
    figure: Fig. 13
    study: nominal
    paper: "the dominant frequency of the horizontal force which is usually twice the flapping frequency"
    reading: "the 2f harmonic of Fx is the largest of 1f-4f"
    predicate: {kind: value, metric: fx_2f_dominance, lo: 0.0, scale: 0.2}
  - id: fig13_tip_alpha_30
    figure: Fig. 13
    study: nominal
    paper: "the maximum angle of attack for the flapping frequency of 6 Hz and the constant velocity of 6 m/s is about 30°"
    reading: "peak |α_tip| in [25°, 35°]"
    predicate: {kind: value, metric: peak_alpha_tip_deg, lo: 25.0, hi: 35.0, scale: 5.0}
    target: 30.0
  - id: fig13_stall_part_of_cycle
    figure: Fig. 13
    study: nominal
    paper: "in some wing sections the stall have been occurred in certain time intervals"
    reading: "the tip is stalled for part of the cycle, not most of it: 0 < stalled fraction ≤ 0.5"
    predicate: {kind: value, metric: stall_fraction_tip, lo: 0.0, hi: 0.5, scale: 0.25}
  - id: fig13_twist_lags_90
    figure: Fig. 13
    study: nominal
    paper: "the phase difference between the elastic twist of the wing sections and the flapping angle is about 90°"
    reading: "|phase(twist) − phase(γ1)| in [70°, 110°]"
    predicate: {kind: value, metric: twist_gamma_lag_deg, lo: 70.0, hi: 110.0, scale: 20.0}
  - id: fig13_twist_opposite_alpha
    figure: Fig. 13
    study: nominal
    paper: "the torsion and attack angles are in an opposite phase"
    reading: "|phase(twist) − phase(α_tip)| ≥ 160°"
    predicate: {kind: value, metric: twist_alpha_lag_deg, lo: 160.0, scale: 20.0}
  - id: fig13_alpha_lags_gamma_90
    figure: Fig. 13
    study: nominal
    paper: "The phase difference between the angle of attack α and the flapping angle γ can also be explained by the same reason (based on the maximum velocity at the angle γ = 0)"
    reading: "the same reason as the twist's 90° (the flapping velocity, largest at γ = 0): |phase(α_tip) − phase(γ1)| in [70°, 110°]"
    predicate: {kind: value, metric: alpha_gamma_lag_deg, lo: 70.0, hi: 110.0, scale: 20.0}
  - id: fig13_fx_negative_intervals
    figure: Fig. 13
    study: nominal
    paper: "There are two reasons for existence of some intervals in which the horizontal force becomes negative ... in some time periods, the useful propulsive power is negative"
    reading: "the net Fx(t) is negative for part of the cycle, not most of it: 0 < fraction ≤ 0.5 (P_useful = Fx·V has its sign at constant V)"
    predicate: {kind: value, metric: fx_negative_fraction, lo: 0.0, hi: 0.5, scale: 0.25}
  - id: fig13_pitch_moment_like_fz
    figure: Fig. 13
    study: nominal
    paper: "the overall behavior of the pitch moment is similar to that of the vertical force, and the minor differences observed in trend of these quantities are due to the difference between the positions vectors"
    reading: "|Pearson r| of My(t) and Fz(t) over the cycle ≥ 0.7: eq 52 sums each strip's Fz times the arm d − c/4, of one sign (−0.0425 to −0.005 m for the chords of 0.25 to 0.1 m at d = 0.02 m), so the likeness is of shape and the arm sets its sign"
    predicate: {kind: value, metric: my_fz_abs_correlation, lo: 0.7, scale: 0.15}

  # ---- Fig. 14: torsional stiffness ----
  - id: fig14_fx_interior_optimum
    figure: Fig. 14
    study: fig14_torsional_stiffness
    paper: "for a certain amount of the torsional stiffness, the propulsive force and efficiency have been approximately maximized"
    reading: "the best mean Fx is inside the GJ range, not at an end"
    predicate: {kind: peak, metric: mean_fx_n, interior: true, scale: 0.1}
  - id: fig14_eta_interior_optimum
    figure: Fig. 14
    study: fig14_torsional_stiffness
    paper: "for a certain amount of the torsional stiffness, the propulsive force and efficiency have been approximately maximized"
    reading: "the best η is inside the GJ range, not at an end"
    predicate: {kind: peak, metric: efficiency, interior: true, scale: 0.1}
  - id: fig14_power_rises
    figure: Fig. 14
    study: fig14_torsional_stiffness
    paper: "power consumption increment due to the increase in the wing torsional stiffness is correctly indicated"
    reading: "P_flap strictly increasing in GJ"
    predicate: {kind: trend, metric: p_flap_w, increasing: true, scale: 0.5}
  - id: fig14_fz_slight
    figure: Fig. 14
    study: fig14_torsional_stiffness
    paper: "due to the zero initial angle of attack ... it is expected that the output be zero. However, the slight variations of the vertical force"
    reading: "|mean Fz| ≤ 0.05 N over the GJ range"
    predicate: {kind: value, metric: mean_fz_n, stat: absmax, hi: 0.05, scale: 0.05}

  # ---- Fig. 15: flapping frequency ----
  - id: fig15_fx_negative_below_3hz
    figure: Fig. 15
    study: fig15_frequency
    paper: "Up to about 3 Hz frequency, the average horizontal force is negative"
    reading: "Fx < 0 at 2 Hz and turns positive between 2.5 and 3.5 Hz"
    predicate: {kind: crossing, metric: mean_fx_n, lo: 2.5, hi: 3.5, scale: 0.5}
    target: 3.0
  - id: fig15_eta_peak_4hz
    figure: Fig. 15
    study: fig15_frequency
    paper: "at a frequency of about 4 Hz, the mamximum efficiency is acheived"
    reading: "arg-max of η in [3.2, 4.8] Hz"
    predicate: {kind: peak, metric: efficiency, lo: 3.2, hi: 4.8, scale: 0.6}
    target: 4.0
  - id: fig15_eta_about_03
    figure: Fig. 15
    study: fig15_frequency
    paper: "The amount of the efficiency is limited to about 0.3"
    reading: "max η over the f range in [0.2, 0.4]"
    predicate: {kind: value, metric: efficiency, stat: max, lo: 0.2, hi: 0.4, scale: 0.1}
    target: 0.3
  - id: fig15_power_rises
    figure: Fig. 15
    study: fig15_frequency
    paper: "Increasing the frequency, directly results in the double increase of the consumed power"
    reading: "P_flap strictly increasing in f"
    predicate: {kind: trend, metric: p_flap_w, increasing: true, scale: 0.5}
  - id: fig15_fx_rise_then_fall
    figure: Fig. 15
    study: fig15_frequency
    paper: "increasing the frequency, moderately increases the average propulsive force and then reduces it"
    reading: "the best mean Fx is inside the f range"
    predicate: {kind: peak, metric: mean_fx_n, interior: true, scale: 0.6}

  # ---- Fig. 16: inner amplitude ----
  - id: fig16_best_a1_25_30
    figure: Fig. 16
    study: fig16_amplitude_inner
    paper: "choosing the amplitude in the range of about 25°-30° is desirable ... the desired choice of the amplitude of the wing first section is about 30°"
    reading: "arg-max of mean Fx in [22.5°, 34.5°]: the paper's 25-30° and its \"about 30°\", widened by up to one 4.5° grid step"
    predicate: {kind: peak, metric: mean_fx_n, lo: 22.5, hi: 34.5, scale: 4.5}
    target: 27.5
  - id: fig16_little_thrust_small_a1
    figure: Fig. 16
    study: fig16_amplitude_inner
    paper: "at low flapping amplitudes, an efficient propulsive force does not essentially produce"
    reading: "Fx at the smallest A1 (15°) is at most half the best Fx (best Fx > 0)"
    predicate:
      kind: relative
      a: {metric: mean_fx_n, at: 15.0}
      b: {metric: mean_fx_n, stat: max}
      hi: -0.5
      scale: 0.25
  - id: fig16_power_second_order
    figure: Fig. 16
    study: fig16_amplitude_inner
    paper: "The variations of the consumed power versus the flapping amplitude are of the second order"
    reading: "log-log slope of P_flap between A1 = 15° and 60° in [1.5, 3]"
    predicate: {kind: value, metric: p_flap_w, stat: loglog_slope, lo: 1.5, hi: 3.0, scale: 0.5}
    target: 2.0
  - id: fig16_fz_falls_a1_above_a2
    figure: Fig. 16
    study: fig16_amplitude_inner
    paper: "Reducing the amplitude of the vertical forces by increasing the flapping amplitude and receding from the amplitude of the wing second section indicates the greater probability of the flow separation"
    reading: "mean Fz at A1 = 60° below that at 28.5° (the grid point nearest A2 = 30°) by ≥ 0.01 N (the paper's \"amplitude\" of a force is the mean its figures plot)"
    predicate:
      kind: greater
      a: {metric: mean_fz_n, at: 28.5}
      b: {metric: mean_fz_n, at: 60.0, plus: 0.01}
      scale: 0.01

  # ---- Fig. 17: outer amplitude ----
  - id: fig17_best_eta_a2_40
    figure: Fig. 17
    study: fig17_amplitude_outer
    paper: "the improved efficiency corresponds to the choice of γ2 = 40"
    reading: "arg-max of η in [35.5°, 44.5°] (40° ± the 4.5° grid step)"
    predicate: {kind: peak, metric: efficiency, lo: 35.5, hi: 44.5, scale: 4.5}
    target: 40.0
  - id: fig17_power_falls
    figure: Fig. 17
    study: fig17_amplitude_outer
    paper: "the effect of the wing second section amplitude on reducing the power consumption"
    reading: "P_flap strictly decreasing in A2"
    predicate: {kind: trend, metric: p_flap_w, increasing: false, scale: 0.5}
  - id: fig17_fz_contrasts_fx
    figure: Fig. 17
    study: fig17_amplitude_outer
    paper: "the behavior of the average vertical force is in contrast to the behavior of the horizontal force"
    reading: "mean Fz and mean Fx anticorrelated over A2 (r ≤ −0.5) and Fz spans ≥ 0.01 N"
    predicate: {kind: contrast, a: mean_fz_n, b: mean_fx_n, min_spread: 0.01, scale: 0.5}
  - id: fig17_a1_more_sensitive_than_a2
    figure: Fig. 17
    study: fig17_amplitude_outer
    paper: "In other words, sensitivity to variations of γ1 is more than γ2"
    reading: "η spreads more over Fig. 16's A1 range than over Fig. 17's A2 range (both 15-60°; η, as in the abstract's sensitivity ranking)"
    predicate:
      kind: greater
      a: {study: fig16_amplitude_inner, metric: efficiency, stat: spread}
      b: {study: fig17_amplitude_outer, metric: efficiency, stat: spread}
      scale: 0.05

  # ---- Fig. 18: forward speed ----
  - id: fig18_eta_improves_with_v
    figure: Fig. 18
    study: fig18_speed
    paper: "increasing the velocity of the flapping wing bird improves the amplitude of the propulsive force and efficiency"
    reading: "η strictly increasing in V up to 8.4 m/s"
    predicate: {kind: trend, metric: efficiency, increasing: true, over: [2.0, 8.4], scale: 0.05}
  - id: fig18_fx_improves_with_v
    figure: Fig. 18
    study: fig18_speed
    paper: "increasing the velocity of the flapping wing bird improves the amplitude of the propulsive force"
    reading: "mean Fx at 8.4 m/s above mean Fx at 2 m/s"
    predicate:
      kind: greater
      a: {metric: mean_fx_n, at: 8.4}
      b: {metric: mean_fx_n, at: 2.0}
      scale: 0.1
  - id: fig18_fx_declines_above_9
    figure: Fig. 18
    study: fig18_speed
    paper: "at forward velocities higher than about 9 m/s, the amount of the drag force overcomes the propulsive force ... the trend of the resultant force will be decelerating"
    reading: "arg-max of mean Fx in [8, 9.6] m/s (Fx falls beyond it)"
    predicate: {kind: peak, metric: mean_fx_n, lo: 8.0, hi: 9.6, interior: true, scale: 0.8}
    target: 9.0
  - id: fig18_fz_falls_with_v
    figure: Fig. 18
    study: fig18_speed
    paper: "the cause of decreasing the vertical aerodynamic force by increasing the velocity is considering the initial angle of attack to be zero in the nominal flight conditions"
    reading: "mean Fz at 10 m/s below that at 2 m/s by ≥ 0.01 N"
    predicate:
      kind: greater
      a: {metric: mean_fz_n, at: 2.0}
      b: {metric: mean_fz_n, at: 10.0, plus: 0.01}
      scale: 0.01

  # ---- Fig. 19: phase lag ----
  - id: fig19_best_eta_180
    figure: Fig. 19
    study: fig19_phase
    paper: "the amplitude of the propulsive and vertical forces as well as the propulsive efficiency are improved by choosing 180, which corresponds to the non-phase state"
    reading: "arg-max of η in [168°, 192°]"
    predicate: {kind: peak, metric: efficiency, lo: 168.0, hi: 192.0, scale: 12.0}
    target: 180.0
  - id: fig19_best_fx_180
    figure: Fig. 19
    study: fig19_phase
    paper: "the amplitude of the propulsive ... forces ... are improved by choosing 180"
    reading: "arg-max of mean Fx in [168°, 192°]"
    predicate: {kind: peak, metric: mean_fx_n, lo: 168.0, hi: 192.0, scale: 12.0}
  - id: fig19_best_fz_180
    figure: Fig. 19
    study: fig19_phase
    paper: "the amplitude of the propulsive and vertical forces as well as the propulsive efficiency are improved by choosing 180"
    reading: "arg-max of mean Fz in [168°, 192°], on a curve spanning ≥ 0.01 N"
    predicate: {kind: peak, metric: mean_fz_n, lo: 168.0, hi: 192.0, min_spread: 0.01, scale: 12.0}
  - id: sec43_one_section_stalls_more
    figure: Section 4.3
    study: single_section
    paper: "in single-section flapping wing, the probability of the flow separation is increased due to the creation of high attack angles in the wing tip areas"
    reading: "the tip of the single-section wing (the nominal with A2 = 0, Fig. 23's first point) is separated for a larger part of the cycle than the nominal articulated wing's"
    predicate:
      kind: greater
      a: {study: single_section, metric: stall_fraction_tip}
      b: {study: nominal, metric: stall_fraction_tip}
      scale: 0.1

  # ---- Fig. 20: incidence ----
  - id: fig20_fz_rises
    figure: Fig. 20
    study: fig20_incidence
    paper: "by increasing the wing initial incidence angle ... the average amount of the produced vertical force increases"
    reading: "mean Fz strictly increasing in α0"
    predicate: {kind: trend, metric: mean_fz_n, increasing: true, scale: 0.05}
  - id: fig20_best_eta_2deg
    figure: Fig. 20
    study: fig20_incidence
    paper: "the wing desired incidence angle can be considered about 2° corresponding to the maximum efficiency point"
    reading: "arg-max of η in [1°, 3°]"
    predicate: {kind: peak, metric: efficiency, lo: 1.0, hi: 3.0, scale: 1.0}
    target: 2.0
  - id: fig20_fx_falls_slightly
    figure: Fig. 20
    study: fig20_incidence
    paper: "the average descent rate of the produced propulsive force under these conditions is small"
    reading: "the fall of mean Fx from α0 = 0° to 10° is smaller than the rise of mean Fz"
    predicate:
      kind: greater
      a: {metric: mean_fz_n, stat: rise}
      b: {metric: mean_fx_n, stat: fall}
      scale: 0.1

  # ---- Table 3 / Fig. 21: the improved design ----
  - id: table3_eta_042
    figure: Table 3
    study: table3
    paper: "the mean propulsive efficiency has been increased 8 percent and reached to 0.42"
    reading: "η of Table 3's design in [0.37, 0.47]"
    predicate: {kind: value, metric: efficiency, lo: 0.37, hi: 0.47, scale: 0.05}
    target: 0.42
  - id: table3_gain_8_percent
    figure: Table 3
    study: table3
    paper: "the mean propulsive efficiency has been increased 8 percent"
    reading: "(η_Table3 − η_nominal)/η_nominal in [3 %, 13 %]"
    predicate:
      kind: relative
      a: {study: table3, metric: efficiency}
      b: {study: nominal, metric: efficiency}
      lo: 0.03
      hi: 0.13
      scale: 0.05
    target: 0.08
  - id: table3_thrust_higher
    figure: Fig. 21
    study: table3
    paper: "the thrust force due to flapping is enhanced comparing to the benchmark simulation in Fig. 13"
    reading: "mean Fx of Table 3's design above the nominal's"
    predicate:
      kind: greater
      a: {study: table3, metric: mean_fx_n}
      b: {study: nominal, metric: mean_fx_n}
      scale: 0.1
  - id: abstract_gain_15_percent
    figure: Abstract
    study: table3
    paper: "the improved version of the bird is being addressed by approximately 15% progress in propulsive efficiency"
    reading: "(η_Table3 − η_nominal)/η_nominal in [10 %, 20 %] (the text of section 4.2 says 8 %: both hold only in [10 %, 13 %])"
    predicate:
      kind: relative
      a: {study: table3, metric: efficiency}
      b: {study: nominal, metric: efficiency}
      lo: 0.10
      hi: 0.20
      scale: 0.05
    target: 0.15
  # The sentence pairs "would increase" with "respectively" and no second list: the items
  # are named in the order in which the sensitivity increases (least sensitive first). An
  # earlier reading of this catalogue took the list as most sensitive first (phase > GJ > A1
  # > f > V); the words do not say "most", and the optimum of Fig. 19 at Ω = 180° inside a
  # range symmetric about it makes the phase the least sensitive variable there, not the
  # most. `order` lists the most sensitive first, so it is the paper's list reversed.
  - id: abstract_sensitivity_ranking
    figure: Abstract
    study: fig19_phase
    paper: "the sensitivity of the bird performance to relative change in design variables would increase for out of phase flapping, second part stiffness, flapping amplitude, frequency and velocity respectively"
    reading: "η sensitivity rising along the list, phase < GJ < A1 < f < V (\"would increase for ... respectively\" read as the order of increasing sensitivity); Spearman ρ ≥ 0.7"
    predicate:
      kind: ranking
      metric: efficiency
      order: [fig18_speed, fig15_frequency, fig16_amplitude_inner, fig14_torsional_stiffness, fig19_phase]
      min_rho: 0.7
      scale: 0.3

  # ---- Section 4.3, Figs. 22-23: single-section vs articulated ----
  - id: fig22_fold_fx_not_improved
    figure: Fig. 22
    study: fig22_fold_welded
    paper: "the zero angle (equivalent to the straight and unfolded wing) is not improved for the average propulsive force"
    reading: "folding does not raise the mean Fx: Fx at fold 0 is the largest"
    predicate:
      kind: greater
      a: {metric: mean_fx_n, at: 0.0}
      b: {metric: mean_fx_n, stat: max, over: [1.0, 50.0]}
      scale: 0.1
  - id: fig22_fold_improves_eta
    figure: Fig. 22
    study: fig22_fold_welded
    paper: "the non-zero folding angle of the wing can help to improve the aerodynamic efficiency"
    reading: "best η over fold > 0 above η at fold 0"
    predicate:
      kind: greater
      a: {metric: efficiency, stat: max, over: [1.0, 50.0]}
      b: {metric: efficiency, at: 0.0}
      scale: 0.05
  - id: fig22_fold_eta_gain_10_percent
    figure: Fig. 22
    study: fig22_fold_welded
    paper: "The improvement of the efficiency and the reduction of the power consumption by creating a proper folding angle are about 10%"
    reading: "(best η over fold > 0 − η at 0)/η at 0 in [5 %, 15 %]"
    predicate:
      kind: relative
      a: {metric: efficiency, stat: max, over: [1.0, 50.0]}
      b: {metric: efficiency, at: 0.0}
      lo: 0.05
      hi: 0.15
      scale: 0.05
    target: 0.10
  - id: fig22_fold_power_lower
    figure: Fig. 22
    study: fig22_fold_welded
    paper: "the reduction of the power consumption by creating a proper folding angle"
    reading: "P_flap at the fold of best η below P_flap at fold 0"
    predicate:
      kind: greater
      a: {metric: p_flap_w, at: 0.0}
      b: {metric: p_flap_w, stat: at_best, best_of: efficiency, over: [1.0, 50.0]}
      scale: 0.5
  - id: fig22_fold_power_10_percent
    figure: Fig. 22
    study: fig22_fold_welded
    paper: "The improvement of the efficiency and the reduction of the power consumption by creating a proper folding angle are about 10%"
    reading: "(P_flap at the fold of best η − P_flap at 0)/P_flap at 0 in [−15 %, −5 %]"
    predicate:
      kind: relative
      a: {metric: p_flap_w, stat: at_best, best_of: efficiency, over: [1.0, 50.0]}
      b: {metric: p_flap_w, at: 0.0}
      lo: -0.15
      hi: -0.05
      scale: 0.05
    target: -0.10
  - id: fig23_active_outer_improves_eta
    figure: Fig. 23
    study: fig23_amplitude_outer_active
    paper: "by activating the wing second section, the performance characteristics and especially the efficiency are improved"
    reading: "η at A2 = 30° above η of the single-section wing (A2 = 0)"
    predicate:
      kind: greater
      a: {metric: efficiency, at: 30.0}
      b: {metric: efficiency, at: 0.0}
      scale: 0.05
  - id: fig23_best_a2_04_06_rad
    figure: Fig. 23
    study: fig23_amplitude_outer_active
    paper: "the appropriate value of the flapping amplitude of the wing second section is about 0.4 rad ... the desired choice of γ2 ... is about 0.6 rad, and the choice of higher γ2 values leads to the efficiency drop"
    reading: "arg-max of η in [0.35, 0.65] rad = [20°, 37.2°]"
    predicate: {kind: peak, metric: efficiency, lo: 20.0, hi: 37.2, interior: true, scale: 6.0}
    target: 28.6
  - id: fig23_fz_rises_a2_above_a1
    figure: Fig. 23
    study: fig23_amplitude_outer_active
    paper: "although considering γ2 amplitude more than γ1 can reduce the propulsive force and even efficiency, it can increase the average lift force"
    reading: "mean Fz at A2 = 60° exceeds that at 30° by ≥ 0.01 N"
    predicate:
      kind: greater
      a: {metric: mean_fz_n, at: 60.0}
      b: {metric: mean_fz_n, at: 30.0, plus: 0.01}
      scale: 0.01
  - id: fig23_fx_falls_a2_above_a1
    figure: Fig. 23
    study: fig23_amplitude_outer_active
    paper: "considering γ2 amplitude more than γ1 can reduce the propulsive force"
    reading: "mean Fx at A2 = 60° below that at 30°"
    predicate:
      kind: greater
      a: {metric: mean_fx_n, at: 30.0}
      b: {metric: mean_fx_n, at: 60.0}
      scale: 0.1
  - id: fig23_fz_rise_matches_fx_fall
    figure: Fig. 23
    study: fig23_amplitude_outer_active
    paper: "The rate of increasing the average lift force and decreasing the average propulsive force, in the range of γ2 amplitude more than that of γ1, are the same"
    reading: "from A2 = 30° to 60° the rise of mean Fz is 0.5-2 times the fall of mean Fx: (rise − fall)/fall in [−50 %, +100 %]"
    predicate:
      kind: relative
      a: {metric: mean_fz_n, stat: rise, over: [30.0, 60.0]}
      b: {metric: mean_fx_n, stat: fall, over: [30.0, 60.0]}
      lo: -0.5
      hi: 1.0
      scale: 0.5
    target: 0.0
  - id: fig23_fz_peak_08_rad
    figure: Fig. 23
    study: fig23_amplitude_outer_active
    paper: "However, this trend continues until γ1 equals to about 0.8 rad. After that, the aerodynamic indices will also drop"
    reading: "the sentence is about γ2 (γ1 is fixed at π/6 here): arg-max of mean Fz over A2 in [0.7, 0.9] rad = [40.1°, 51.6°], inside the range, on a curve spanning ≥ 0.01 N"
    predicate: {kind: peak, metric: mean_fz_n, lo: 40.1, hi: 51.6, interior: true, min_spread: 0.01, scale: 6.0}
    target: 45.8
