# Fitted by srs-sim fit to the card config/cards/synthetic_62_39.csv (1501 points, 4 SPM)
# from config/well_62_39.yaml: fitted rod_damping.damping_factor, well.dynamic_fluid_level;
# residual RMS 0.840 % of the card's load range (a priori 3.720 %), of this file's card at stroke 4 of a run from its initial state (srs-sim run --params this file publishes it as that stroke).
# The load cell (not a parameter of the well, not applied here): gain 0.97208 +- 0.0011, offset 517.4 +- 56 N.
# Every other value is the input file's.
# Well #62-39 of Xing & Dong (2014), Section 4 ("basic parameters").
# Every value names its source: "paper 4" = the paper's Section 4 list;
# values the paper does not give carry the physical reason for the choice
# (chosen once, a priori, not tuned to the measured card).
/**:
  ros__parameters:
    rod_damping:
      damping_factor: 0.2006905  # fitted by srs-sim fit: rod_damping.damping_factor a priori 0.1, 1-sigma 0.00105
    publish_rate: 100.0          # INTERFACE.md default
    real_time_factor: 1.0        # wall clock
    publish_clock: false         # wall-clock run: /clock not needed
    well:
      name: well_62_39           # paper 4: well number #62-39
      pump_depth: 2000.0         # paper 4: pump setting depth L_pd = 2000 m
      dynamic_fluid_level: 1648.0806  # fitted by srs-sim fit: well.dynamic_fluid_level a priori 1600, 1-sigma 1.62; was: paper 4: depth of dynamic liquid level H_dl = 1600 m
    rod_string:
      section_lengths: [1200.0, 800.0]       # paper 4: SRS 22 x 1200 m + 19 x 800 m
      section_diameters: [0.022, 0.019]      # paper 4: 22 mm and 19 mm rods
      section_youngs_moduli: [2.1e11, 2.1e11]  # paper 4: E_1 = E_2 = 2.1e11 Pa
      section_densities: [7850.0, 7850.0]    # paper 4: rho_1 = rho_2 = 7850 kg/m^3
      element_length: 4.0        # paper 3: 500 elements of 4 m
      initial_state: static      # MODEL.md 6: start from static equilibrium, not Eq. 33
    rod_friction:
      form: physical             # MODEL.md 1: drag against the anchored tubing liquid
      gibbs_damping: 0.1         # only used with form: gibbs; a typical light-oil value
      regularization_velocity: 1.0e-4  # far below any rod speed of interest (~1 m/s)
    fluid:
      density: 870.0             # paper 4: crude oil rho_o = 870 kg/m^3
      # Not in the paper. A medium crude (870 kg/m^3, ~31 API) at the ~60-70 C of
      # 2000 m depth has a dead-oil viscosity of a few tens of mPa*s; Newtonian
      # (n = 1) is the neutral choice until the pump issue studies n < 1.
      consistency: 0.05
      flow_index: 1.0
    tubing:
      outer_diameter: 0.073      # paper 4: tubing OD 73 mm
      inner_diameter: 0.062      # API 2-7/8 in, 6.5 lb/ft tubing: ID 62.0 mm (for the 73 mm OD of the paper)
      anchored: true             # MODEL.md 3: anchored tubing is the default
      youngs_modulus: 2.1e11     # steel tubing
    wellhead:
      tubing_pressure: 3.0e5     # paper 4: oil pressure P_o = 0.3 MPa
      polished_rod_diameter: 0.03175  # not in the paper: 1-1/4 in, the usual polished rod above 22 mm (7/8 in) rods
      casing_pressure: 5.0e5     # paper 4: casing pressure P_c = 0.5 MPa
      # The paper's model has no dry friction; kept out so the card is the paper's model of the
      # well (the table's defaults, 445 N = 100 lbf each, move PPRL +1.2 % and MPRL -4.6 %).
      stuffing_box_friction: 0.0
    pump:
      model: chamber             # MODEL.md 3: chamber with gas, leakage, friction and valve losses
      plunger_diameter: 0.038    # paper 4: pump diameter D_p = 38 mm
      plunger_mass: 8.0          # a 1.2 m steel plunger of 38 mm OD, ~5 mm wall, with its cage and valve
      # Not in the paper. API 11AX plungers are 2-6 ft long; 4 ft (1.2 m) is the common
      # metal plunger for a 1.5 in (38 mm) pump.
      plunger_length: 1.2
      # Radial gap 0.05 mm: an API "-004" fit (0.004 in diametral), a usual fit for
      # medium crude; MODEL.md section 2 uses the same gap.
      clearance: 5.0e-5
      friction: clearance        # Eq. 15 from the clearance flow profile (MODEL.md 2)
      leakage: true              # Eq. 18
      valve_loss: true           # Eq. 23
      # API 1.5 in ball-and-seat valves: seat bore ~19 mm (area 2.8e-4 m^2, A_p/A_v = 4).
      valve_port_area: 2.8e-4
      valve_flow_coefficient: 0.7  # sharp-edged orifice with a ball in the flow, 0.6-0.8 in valve tests
      valve_count: 1.0           # one travelling valve (the usual insert pump)
      # Dead volume: cage and seat below the plunger at its lowest point, ~0.1 m of
      # barrel (A_p*0.1 m), a compression ratio above 10 as pump makers specify.
      dead_volume: 1.1e-4
      spacing: 0.3               # plunger spaced 0.3 m off bottom at rest: the rods' overtravel stays above the seat
      # Paper 4: gas-oil ratio 50 % (m^3/m^3 at surface conditions). Free at the intake
      # pressure (~3.9 MPa) with none dissolved: 0.5 * 0.1 MPa / 3.9 MPa = 0.013 (upper bound).
      gas_liquid_ratio: 0.013
      polytropic_exponent: 1.2   # fast compression of natural gas in the pump: between isothermal 1.0 and adiabatic 1.3
      liquid_bulk_modulus: 1.5e9 # crude oil at reservoir temperature, 1.3-1.7 GPa
      mechanical_friction: 0.0   # not in the paper's model (see wellhead.stuffing_box_friction)
    reservoir:
      inflow: none               # paper 4: the dynamic level is given (1600 m) and held
      pressure: 12.0e6           # used only with inflow: linear/vogel
      productivity_index: 2.0e-11  # used only with inflow: linear/vogel
      mid_perforation_depth: 2500.0  # paper 4: middle depth of oil L_z = 2500 m
    casing:
      inner_diameter: 0.1243     # API 5.5 in, 17 lb/ft casing (124.3 mm ID) around the 73 mm tubing
    absorber:
      enabled: false             # paper 4.1 card: no absorber is mentioned; 4.3 studies one
      stiffness: 2.0e6           # paper 4.3: k0 = 2.0e6 N/m
      damping: 6.0e5             # paper 4.3: c0 = 6.0e5 N*s/m
    drive:
      mode: internal             # built-in unit; external follows polished_rod/command
      spm: 4.0                   # paper 4: stroke number 4 1/min
      stroke_length: 5.0         # paper 4: stroke length S = 5 m
      command_timeout: 1.0       # 100 missed samples at 100 Hz: the command source is gone
      stop_time: 3.0             # a beam unit with brake stops in a few seconds
      spm_rate: 0.5              # a VSD ramps a beam unit by about 0.5 SPM per second
    unit:
      # Paper 4: pumping unit YCYJ12-5-89HB (12 t beam load, 5 m stroke, 89 kN*m reducer).
      # Its linkage is not published: paper_substitute is the API C-320D-256-120
      # conventional unit (A, C, I, P, H, G, R as published; source in surface_unit/beam_geometry.py) scaled to
      # an exact 5 m stroke; set geometry: custom and the API dimensions to use another.
      geometry: paper_substitute
      rotation: clockwise        # the usual field set-up (wellhead to the right)
      counterbalance_moment: 0.0 # 0 = balanced for the static loads, as an operator balances from a card
      counterweight_phase_angle: 0.0  # conventional unit: no crank offset
      beam_inertia: 60000.0      # walking beam + horsehead of a 12 t unit, about the centre bearing (assumed)
      crank_inertia: 0.0         # 0 = counterweights as a point mass at the crank radius
      motor_rated_power: 30000.0 # paper 4: 30 kW YCCH250-8 high-slip motor
      motor_pole_count: 8.0      # paper 4: YCCH250-8, the -8 is the pole count
      motor_rated_frequency: 50.0  # Chinese grid
      motor_rated_slip: 0.1      # YCCH "high rotating variation" motors: 8-13 % slip at rating
      motor_breakdown_torque_ratio: 2.8  # high-slip pumping motors, 2.5-3
      motor_rated_efficiency: 0.86 # a 30 kW high-slip motor (the slip costs efficiency)
      motor_rotor_inertia: 0.8   # a 30 kW 8-pole rotor
      motor_sheave_diameter: 0.3 # paper 4: small pulley D_1 = 0.3 m
      unit_sheave_diameter: 0.9  # paper 4: big pulley D_2 = 0.9 m
      gearbox_ratio: 35.0        # paper 4: transmission ratio i_box = 35
      gearbox_efficiency: 0.95   # paper 4: efficiency of the gearbox system 0.95
      brake_torque: 89000.0      # the reducer rating of a -89 unit: the brake can hold it
      slip_compensation: true    # the VSD holds drive.spm
      initial_motion: steady     # start pumping at once, from the bottom of the stroke
      command_lead: 0.05         # srs-sim unit only: commands lead the well by 50 ms
    numerics:
      integrator: auto           # RK4 (paper 3); ETDRK4 on the absorber node when there is one
      time_step: 0.0             # automatic: from the stability limit of the string
      stability_safety: 0.9      # 10 % margin below the RK4 limit for friction and pump stiffness
      steady_state_tolerance: 1.0e-3  # paper 3: successive strokes agree
    record:
      enabled: false             # recording is switched on by the record service or parameter
      path: bags                 # bags/<well>_<UTC time>/ under the working folder
      topics: []                 # empty: record every topic
