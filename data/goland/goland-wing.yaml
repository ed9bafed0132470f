# The Goland wing: a uniform cantilever wing, the classical benchmark of bending-torsion flutter
# (M. Goland, "The flutter of a uniform cantilever wing", J. Appl. Mech. 12(4), 1945; the data as
# in Patil, Hodges & Cesnik, J. Aircraft 38(1), 2001). Strip theory with Theodorsen's unsteady
# aerodynamics and a lift-curve slope of 2 pi, as in the classical solution. SI units;
# docs/flutter.md gives the model and the comparison with the published results.
name: goland-wing

wing:
  semi_span_m: 6.096                 # 20 ft
  chord_m: 1.8288                    # 6 ft
  elastic_axis_chord_fraction: 0.33  # from the leading edge
  cg_chord_fraction: 0.43            # section centre of mass, 0.1 chord aft of the elastic axis
  ei_flap_nm2: 9.77e6
  gj_nm2: 0.988e6
  mass_per_length_kgpm: 35.71
  torsional_inertia_kgm2pm: 8.64     # mass moment of inertia per length about the elastic axis

structure:
  elements: 24                       # frame elements along the semi-span
  modes: 6                           # lowest bending and torsion modes kept
  damping_ratio: 0.0                 # no structural damping (the classical case)

aerodynamics:
  strips: 24                         # equal strips along the semi-span
  lift_curve_slope_per_rad: 6.283185307179586

sweep:
  # Goland's solution is for standard sea-level air, 0.002378 slug/ft^3 (also the textbook
  # version of Bisplinghoff, Ashley & Halfman, 1955). Later studies often quote 1.02 kg/m^3; at
  # that density the same model flutters at a higher speed (docs/flutter.md).
  density_kgpm3: 1.225
  airspeed_min_mps: 5.0
  airspeed_max_mps: 200.0
  points: 40
