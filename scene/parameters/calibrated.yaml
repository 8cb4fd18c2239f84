# The committed parameter set: the default of every scene (model.parameter_set: calibrated).
# Fitted from this workbench's own DEM by the calibration (workflow/rules/calibration.smk);
# one-sigma uncertainties, residuals, angles and seeds under 'fit'. The default run refits it
# (results/calibration/parameters.yaml) and its DEM comparisons use the refit. The uncalibrated
# placeholder is scene/parameters/default.yaml.
name: calibrated
calibrated: true
provenance: 'fitted from this workbench''s DEM (same contact model): mu(I), phi(I)
  and a from steady monodisperse chutes at 21, 22, 23, 24, 25, 26 deg (rejected: none);
  c from the y_com(t) of calib-binary; chi_phi (composition-dependent phi_max, used
  only with model.phi_composition) from their bulk phi; b and the Yennemadi constants
  as given by the paper. Committed from the default calibration (snakemake calibration,
  config/calibration/, small variant, seed 1; runs below 24 deg extended from t =
  150 to 250 by a restart); mu_m and I0 are weakly determined (the DEM reaches I <=
  0.3): the curve holds in that range of I'
date: 2026-12-12 22:34 UTC
values:
  mu_s: 0.3588847550291601
  mu_m: 0.789030261814924
  I0: 0.5076435960148186
  phi_max: 0.5903098874253945
  beta: 0.14138362090014628
  a: 0.11800410622332844
  c: 2.414504667287789
  b: 0.041
  lambda1: 20.3
  lambda2: 2.11
  R1: 0.25
  R2: 4.17
  chi_phi: 0.20494152027403753
fit:
  scenes:
  - results/calib-binary.small/calibration
  - results/calib-mono-th21.small/calibration
  - results/calib-mono-th22.small/calibration
  - results/calib-mono-th23.small/calibration
  - results/calib-mono-th24.small/calibration
  - results/calib-mono-th25.small/calibration
  - results/calib-mono-th26.small/calibration
  seeds:
    calib-mono-th21.small:
    - 1
    calib-mono-th22.small:
    - 1
    calib-mono-th23.small:
    - 1
    calib-mono-th24.small:
    - 1
    calib-mono-th25.small:
    - 1
    calib-mono-th26.small:
    - 1
    calib-binary.small:
    - 1
  variant: small
  angles_used:
  - 21.0
  - 22.0
  - 23.0
  - 24.0
  - 25.0
  - 26.0
  angles_rejected: {}
  mu_of_I:
    values:
      mu_s: 0.3588847550291601
      mu_m: 0.789030261814924
      I0: 0.5076435960148186
    sd:
      mu_s: 0.019877376086605565
      mu_m: 0.2949064803775141
      I0: 0.5644331338995678
    rms_residual: 0.024851724225149217
    n_points: 52
  weakly_determined:
    I0: '0.508 +- 0.56: the steady angles reach I <= 0.3 only, short of the saturation
      of mu(I); the fitted curve holds in the fitted range of I'
  I_range:
  - 0.031884796501409025
  - 0.3030370342789517
  phi_of_I:
    values:
      phi_max: 0.5903098874253945
      beta: 0.14138362090014628
    sd:
      phi_max: 0.0008143690392556388
      beta: 0.004683443141964125
    rms_residual: 0.002513602462432284
    n_points: 52
  pressure_ratio:
    values:
      a: 0.11800410622332844
    sd:
      a: 0.007340291920824312
    rms_residual: 0.00920960868675778
    n_points: 6
  drag:
    values:
      c: 2.414504667287789
    sd:
      c: 0.046686371326539106
    rms_residual: 0.23882171659755722
    n_points: 202
    misfit: sum over species and DEM frames of (y_com(t) - y_com(0)) model - DEM
    bounds:
    - 0.5
    - 30.0
  phi_composition:
    values:
      chi_phi: 0.20494152027403753
    sd:
      chi_phi: 0.03952936836827219
    rms_residual: 0.010869993097916336
    n_points: 6
  per_angle:
  - theta: 21.0
    state: steady
    v_avg_change:
    - 0.1844113427488877
    window:
    - 175.0
    - 250.0
    v_avg_end: 0.4392648675384806
    tan_theta: 0.3838640350354158
    mu: 0.3988333821084972
    mu_sd: 0.009918134438028916
    I: 0.042379668180825794
    I_sd: 0.009948255751168564
    phi: 0.5836715047486225
    phi_sd: 0.0027730149384012116
    P_over_sigma_yy: 0.9532620367951209
    P_over_sigma_yy_sd: 0.01498297014071657
    tau_over_sigma_yy: 0.38010529751319583
    h: 12.214539528888801
    n_bulk_bins: 8
    n_frames: 38
    case: calib-mono-th21.small
    seeds:
    - 1
    scene: calib-mono-th21
    variant: small
    species:
    - S
    diameters:
    - 1.0
  - theta: 22.0
    state: steady
    v_avg_change:
    - 0.10223073426198778
    window:
    - 175.0
    - 250.0
    v_avg_end: 1.2910755118059412
    tan_theta: 0.4040262258351568
    mu: 0.4065587907867676
    mu_sd: 0.012826395431542355
    I: 0.08690704212527434
    I_sd: 0.004788680757839086
    phi: 0.5785220237421406
    phi_sd: 0.0025874273654342456
    P_over_sigma_yy: 0.9569137552709678
    P_over_sigma_yy_sd: 0.024176289041542422
    tau_over_sigma_yy: 0.38883838352164524
    h: 12.397861614528153
    n_bulk_bins: 8
    n_frames: 38
    case: calib-mono-th22.small
    seeds:
    - 1
    scene: calib-mono-th22
    variant: small
    species:
    - S
    diameters:
    - 1.0
  - theta: 23.0
    state: steady
    v_avg_change:
    - -0.006376088364412279
    window:
    - 175.0
    - 250.0
    v_avg_end: 1.769642779838819
    tan_theta: 0.42447481620960476
    mu: 0.4440346658636187
    mu_sd: 0.011602387320293395
    I: 0.1317317112281082
    I_sd: 0.012604700942976785
    phi: 0.572523080379495
    phi_sd: 0.0018257482705630373
    P_over_sigma_yy: 0.9583827492946144
    P_over_sigma_yy_sd: 0.01720163022132528
    tau_over_sigma_yy: 0.42546403921040654
    h: 12.656543638987253
    n_bulk_bins: 9
    n_frames: 38
    case: calib-mono-th23.small
    seeds:
    - 1
    scene: calib-mono-th23
    variant: small
    species:
    - S
    diameters:
    - 1.0
  - theta: 24.0
    state: steady
    v_avg_change:
    - 0.030223038913378353
    window:
    - 105.0
    - 150.0
    v_avg_end: 2.4478882198204497
    tan_theta: 0.4452286853085362
    mu: 0.4702706143335569
    mu_sd: 0.03545865058937889
    I: 0.17576226485988314
    I_sd: 0.023068614595253174
    phi: 0.5661545732565598
    phi_sd: 0.0018729143432912846
    P_over_sigma_yy: 0.9375358161799201
    P_over_sigma_yy_sd: 0.021589661855907036
    tau_over_sigma_yy: 0.44048757157866314
    h: 12.804093241790982
    n_bulk_bins: 9
    n_frames: 23
    case: calib-mono-th24.small
    seeds:
    - 1
    scene: calib-mono-th24
    variant: small
    species:
    - S
    diameters:
    - 1.0
  - theta: 25.0
    state: steady
    v_avg_change:
    - -0.009193232890633328
    window:
    - 105.0
    - 150.0
    v_avg_end: 3.1729295366287342
    tan_theta: 0.4663076581549986
    mu: 0.5025682426322771
    mu_sd: 0.025919897273654773
    I: 0.2213884878979773
    I_sd: 0.021688179033316286
    phi: 0.5588129910989462
    phi_sd: 0.0028464281995747363
    P_over_sigma_yy: 0.9399641546877372
    P_over_sigma_yy_sd: 0.01749166700514305
    tau_over_sigma_yy: 0.4722673145981509
    h: 12.952621532192692
    n_bulk_bins: 9
    n_frames: 23
    case: calib-mono-th25.small
    seeds:
    - 1
    scene: calib-mono-th25
    variant: small
    species:
    - S
    diameters:
    - 1.0
  - theta: 26.0
    state: steady
    v_avg_change:
    - 0.019432569532707885
    window:
    - 105.0
    - 150.0
    v_avg_end: 4.024924215156605
    tan_theta: 0.48773258856586144
    mu: 0.5007717991946632
    mu_sd: 0.026595769099865815
    I: 0.26008516542050536
    I_sd: 0.019895972130388486
    phi: 0.5523326697460235
    phi_sd: 0.0028360010460707174
    P_over_sigma_yy: 0.9594855279962032
    P_over_sigma_yy_sd: 0.0438088236703293
    tau_over_sigma_yy: 0.4795298262032003
    h: 13.092432957790201
    n_bulk_bins: 9
    n_frames: 23
    case: calib-mono-th26.small
    seeds:
    - 1
    scene: calib-mono-th26
    variant: small
    species:
    - S
    diameters:
    - 1.0
  settings:
    enabled: true
    scenes_dir: config/calibration
    min_steady_angles: 4
    steady_fraction: 0.3
    steady_tolerance: 0.2
    v_arrest: 0.05
    bin_width: 1.0
    drag_bounds:
    - 0.5
    - 30.0
  not_fitted:
    b: 0.041
    lambda1: 20.3
    lambda2: 2.11
    R1: 0.25
    R2: 4.17
