# The Monte-Carlo campaign of the reference paper (Sec. IV.B): 1000 takeoffs with dispersed
# take-off airspeed, pitch-moment derivatives and gust length, every gust of the same energy.
# Format: docs/campaign-format.md. Run with: hale mc --campaign data/campaigns/takeoff.yaml
name: takeoff
description: >
  Paper Sec. IV.B: V_to +-1 m/s uniform; C_malpha and C_mq +-15 % normal (sigma 5 %, truncated at
  3 sigma); 1-cos gust gradient H uniform 5-35 m at constant energy 1.2 (Eq. 17), from 8 s;
  the gust blows up or down with equal probability (the paper flies updrafts only; the downdraft
  pushes the aircraft towards the ground, so both are flown).
runs: 1000
master_seed: 20250611
scenario: ../scenarios/takeoff.yaml

# Every run and the reference run (the reference then turns the wind off again).
set:
  scenario.wind.enabled: true
  scenario.wind.gust.energy_m3ps2: 1.2  # Eq. 17: the scenario derives U_ds from it and H
  scenario.wind.gust.start_s: 8

# The reference (nominal) run only: no wind; the dispersed values keep their nominal.
reference:
  scenario.wind.enabled: false

dispersions:
  - key: scenario.initial.veas_mps        # take-off EAS, nominal 10 m/s
    distribution: uniform
    reference: offset
    min: -1.0
    max: 1.0
  - key: aircraft.uncertainty.cm_alpha_factor  # C_m_alpha scale, nominal 1
    distribution: truncated_normal
    reference: relative
    sigma: 0.05                           # 3 sigma = 15 %
    min: -0.15
    max: 0.15
  - key: aircraft.uncertainty.cm_q_factor      # C_m_q scale, nominal 1
    distribution: truncated_normal
    reference: relative
    sigma: 0.05
    min: -0.15
    max: 0.15
  - key: scenario.wind.gust.gradient_m    # gust gradient H; 2H = V_to * 7 s gives 35 m
    distribution: uniform
    reference: absolute
    min: 5.0
    max: 35.0
  - key: scenario.wind.gust.sign          # +1: along direction (up), -1: against it (down)
    distribution: discrete
    values: [1, -1]                       # equal weights

deviation:
  channel: altitude_m      # dh(t) = h(t) - h_nom(t)
  bound: 1.150             # m: the IQC bound at b = 0.51 of the shipped aircraft (hale study,
                           # docs/study.md; the paper's DLR aircraft: 4.0 m); hale study passes its own
  confidence: 0.95
  quantiles: [0.0, 0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99, 1.0]
