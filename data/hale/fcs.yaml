# Flight-control laws of the shipped HALE aircraft (docs/fcs.md, keys in docs/fcs-format.md).
# Continuous-time blocks executed as discrete-time software at sample_rate_hz (Tustin transform,
# prewarped filters). Gains are SI: rad of surface per rad, per rad/s, per m/s. Every value can be
# overridden with --set fcs.<path>=<value>, e.g. --set fcs.pitch.k_theta=1.0.
# The gains started as a design on a representative linear plant (short period 2.5 rad/s,
# phugoid 0.5 rad/s, 40 rad/s actuator); the pitch attitude, pitch-rate and speed gains are retuned
# on the linearised aircraft so that, broken at the elevator input, the loop has a symmetric disk
# margin b >= 0.5 at trim and along the nominal takeoff (b = 0.595-0.661 measured with
# `hale margins`; docs/fcs.md, docs/linearize.md). The other gains are the starting design.

sample_rate_hz: 50
anti_windup: true  # conditional integration against saturated commands (false only for studies)

transition:
  fade_time_constant_s: 1.0  # decay of the offset a mode change leaves on a surface

# The actuator envelope the laws respect (must agree with the aircraft's actuator data).
surfaces:
  elevator: {min_deg: -25, max_deg: 25, rate_max_degps: 60}
  aileron: {min_deg: -20, max_deg: 20, rate_max_degps: 60}
  rudder: {min_deg: -25, max_deg: 25, rate_max_degps: 60}
  throttle: {min: 0, max: 1, rate_max_per_s: 0.5}

# Filters on the sensor signals: noise on air data, actuator/structure roll-off on body rates.
sensor_filters:
  veas: {type: lowpass1, corner_radps: 3}
  climb_rate: {type: lowpass1, corner_radps: 3}
  pitch_rate: {type: lowpass1, corner_radps: 30}
  roll_rate: {type: lowpass1, corner_radps: 30}
  yaw_rate: {type: lowpass1, corner_radps: 30}

# Inner loop, rate command / attitude hold: elevator = -(k_theta e + I + k_q (q_ref - q)).
pitch:
  k_theta: 1.15          # rad elevator per rad attitude error
  k_theta_i_per_s: 0.3   # rad elevator per rad s
  k_q_s: 0.45            # rad elevator per rad/s pitch rate
  integrator_limit_deg: 20
  theta_cmd: {min_deg: -10, max_deg: 20, rate_max_degps: 5}

# Autopilot speed loop on pitch: theta_cmd = theta_ff + k_v (V - V_ref) + I_v (+ climb feed).
speed:
  k_v_rad_per_mps: 0.04  # 0.06 in the starting design, which cost disk margin (docs/fcs.md)
  k_v_i_rad_per_m: 0.01
  integrator_limit_deg: 15
  veas_ref_rate_max_mps2: 0.5

# Autopilot climb-rate loop on thrust, engaged when a climb rate is commanded.
climb:
  k_hdot_per_mps: 0.3        # throttle per m/s climb-rate error
  k_hdot_i_per_m: 0.15       # throttle per m
  k_theta_rad_per_mps: 0.03  # attitude feed of the climb-rate error
  climb_rate_ref_rate_max_mps2: 0.5

# Lateral: roll-attitude hold through the ailerons (wings level for roll_cmd = 0).
roll:
  k_phi: 1.5
  k_phi_i_per_s: 0.1
  k_p_s: 0.6
  integrator_limit_deg: 10
  phi_cmd: {max_deg: 15, rate_max_degps: 5}

# Yaw damper through the rudder on washed-out yaw rate.
yaw_damper:
  k_r_s: 1.0
  washout: {type: washout, corner_radps: 0.5}
