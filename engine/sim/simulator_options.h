// Parameters of the rigid-flexible coupling bearing model that the request does not carry:
// material, conformity, clearance, masses, housing ring, damping and numerics. Defaults
// describe the CWRU rig's drive-end 6205-2RS in its motor end-bell; each says where it
// comes from or what is assumed.
#ifndef BEARINGDX_ENGINE_SIM_SIMULATOR_OPTIONS_H_
#define BEARINGDX_ENGINE_SIM_SIMULATOR_OPTIONS_H_

#include <string>

namespace bdx {

// How a ball drops into a local defect (paper §4 and DESIGN §1.1).
enum class DefectProfile {
  // The ball centre can only drop until it touches both edges of the pit: the extra gap at
  // distance e from the nearer edge is min(h, e²/(2 R_x)), R_x the effective radius of the
  // contact in the rolling direction (ball and race curvatures). Over the centre of a narrow
  // pit this is l²/(8 R_x), ≈ l²/(4 D_b) for a flat race. Entry and exit are smooth.
  kCurvatureLimited,
  // The paper's form: the gap grows by the full depth h the moment the ball is over the pit.
  kInstantaneous,
};

// The cage slip `diagctl calibrate` sets a priori (SimulatorOptions::cage_slip_jitter): the
// middle of the 1–2 % that rolling bearings show (Randall & Antoni 2011).
inline constexpr double kAPrioriCageSlip = 0.015;

struct SimulatorOptions {
  // --- Material (bearing steel, AISI 52100; brief: E = 208 GPa, ν = 0.3, ρ = 7850) ---
  double youngs_modulus_pa = 208e9;
  double poisson_ratio = 0.3;
  double density_kg_m3 = 7850;

  // --- Contact geometry ---
  // Groove radius / ball diameter. Not published for the CWRU bearing; 0.52 is the usual
  // deep-groove value (Harris: 0.515–0.53).
  double inner_conformity = 0.52;
  double outer_conformity = 0.52;
  // Diametral internal clearance P_d (Harris), µm. SKF 6205 "normal" (CN) radial internal
  // clearance is 5–20 µm; 10 µm assumed for a mounted bearing.
  double diametral_clearance_um = 10;
  // Axial preload, N: the wave spring of an electric motor pushing the outer ring axially, so
  // that every ball is loaded at a contact angle (axial_preload.h; SKF's guide for motors,
  // MotorAxialPreloadN, gives 187.5 N for the 6205). 0 = none (the model without it,
  // unchanged output): the radial load zone is then set by the load and the clearance alone.
  // The planar model carries it as a radial interference equal to each ball's radial load.
  double axial_preload_n = 0;

  // --- Masses and loads ---
  // Shaft + inner ring share carried by the drive-end bearing, kg. Assumed: half of the
  // ≈5 kg rotor of the CWRU 2-hp Reliance motor.
  double shaft_mass_kg = 2.5;
  // Ball mass, kg; 0 = from density and diameter (2.06 g for the 6205's 7.94 mm ball).
  double ball_mass_kg = 0;
  // Rotor unbalance m·e, kg·m: ISO 1940 grade G2.5 for 2.5 kg at 1797 rpm (e·ω = 2.5 mm/s).
  double unbalance_kg_m = 3.3e-5;
  // Static radial load on the bearing from the machine itself (coupling misalignment, belt,
  // the rotor's own bow), N, downward, added to every request's radial_load_n. 0 = the rotor
  // weight alone. Not visible in a healthy spectrum; the reference-fault calibration
  // (engine/build/fault_calibration.h) fits it, and says so.
  double machine_radial_load_n = 0;
  // Gravity, m/s², acting downward (toward the load centre at 6:00). 0 switches it off.
  double gravity_m_s2 = 9.80665;

  // --- Outer ring + housing (curved-beam FE ring) ---
  // The outer ring and the end-bell boss around it are one ring from the outer raceway
  // radius (D + d)/2 out to this radius, mm. Assumed: 36 mm (2.5 mm ring wall + ≈10 mm boss).
  double housing_outer_radius_mm = 36;
  // Axial width of that ring, mm. Assumed: 20 mm (bearing 15 mm plus the boss shoulder).
  double housing_width_mm = 20;
  // Number of curved-beam elements around the ring; a multiple of 4 so that 12, 3, 6 and
  // 9 o'clock are nodes. 48 converges the retained modes to < 0.1 % (ring_fe_test).
  int ring_elements = 48;
  // The housing is held by the motor frame over an arc centred on 6:00, degrees (total).
  double support_arc_deg = 90;
  // Total radial and tangential stiffness of that support, N/m, shared equally by the nodes
  // in the arc. Assumed: places the housing's rigid-body bounce near 2.8 kHz, where the
  // CWRU drive-end spectra show their main resonance band (calibration refines it).
  double support_radial_stiffness_n_m = 1.2e8;
  double support_tangential_stiffness_n_m = 1.2e8;
  // Rayleigh damping C = α M + β K of the ring (paper eq. 2). Assumed: ζ ≈ 2 % at 3–8 kHz.
  double rayleigh_alpha_1_s = 60;
  double rayleigh_beta_s = 1.2e-6;
  // Modal reduction: ring modes up to max(mode_cutoff_hz, mode_cutoff_nyquist_factor ·
  // output Nyquist) are kept; higher modes are static-free and dropped (their response
  // above the output band is removed by the anti-alias filter anyway).
  double mode_cutoff_hz = 25000;
  double mode_cutoff_nyquist_factor = 3;

  // --- Damping of the rigid bodies (not in the paper; without it the shaft-on-balls and
  // ball modes ring for ever) ---
  // Viscous damping of the shaft to ground (the rotor's other bearing, seals), N·s/m.
  // ζ ≈ 2 % of the shaft-on-bearing mode.
  double shaft_damping_n_s_m = 600;
  // Viscous damping in each Hertz contact while it is closed, N·s/m (lubricant film).
  // ζ ≈ 5 % of a ball's radial mode between the races.
  double contact_damping_n_s_m = 20;
  // Cage pocket stiffness and damping holding each ball at its cage angle (tangential DOF),
  // N/m and N·s/m. The tangential DOF does not load the races (contacts act radially).
  double cage_stiffness_n_m = 3e5;
  double cage_damping_n_s_m = 5;

  // --- Defects ---
  DefectProfile defect_profile = DefectProfile::kCurvatureLimited;
  // The pit as a 2-D footprint against the Hertz contact ellipse (issue 12; defect_geometry.h,
  // EllipsePitGap): DefectSpec::width_mm along the rolling direction, across_mm across it;
  // the part of the loaded ellipse over the pit loses its support and the rest carries the
  // ball. CWRU's EDM holes (0.18–0.53 mm) are narrower than the contact (2a ≈ 0.6–0.8 mm),
  // so the rims keep carrying part of the load. The shipped calibration (v4) and `diagctl
  // calibrate` turn it on. false: the pit is a slot across the whole groove (the model
  // without it, unchanged output).
  bool pit_contact_ellipse = false;

  // --- Kinematics and sensor ---
  // Cage slip: the cage (and the balls' roll) runs at ω_c (1 + ε(t)), ε an Ornstein–Uhlenbeck
  // process of this RMS (relative; real bearings slip 1–2 %) and correlation time, drawn from
  // the request's seed, so that defect impacts are not a perfectly periodic train. The shaft
  // keeps its speed. 0 = rigid kinematics (the model without it, unchanged output).
  double cage_slip_jitter = 0;
  double cage_slip_correlation_s = 0.02;
  // Angle of ball 0 at t = 0, degrees from the load centre (0 = ball at 6:00).
  double cage_initial_angle_deg = 0;
  // Accelerometer position on the housing, degrees from the load centre: 180 = 12 o'clock
  // (CWRU drive-end sensor).
  double sensor_angle_deg = 180;
  // The transfer path from the housing to the accelerometer as a single-DOF resonator (the
  // sensor and its mount, Sawalhi & Randall 2008): the sensor reads the absolute acceleration
  // of a mass on a spring-damper whose base is the housing at the sensor angle,
  //   T(s) = (2ζω_n s + ω_n²) / (s² + 2ζω_n s + ω_n²).
  // Natural frequency, Hz; 0 = rigidly mounted (T = 1, the model without it). Fitted by the
  // calibration on the healthy spectrum.
  double sensor_mount_hz = 0;
  // ζ of that resonator (fraction of critical damping), in (0, 1].
  double sensor_mount_damping_ratio = 0.05;

  // --- Numerics ---
  // Largest integration step, s. The step is also shortened so that the shortest defect
  // passage spans defect_steps steps and the fastest retained mode or ball contact
  // oscillation spans mode_steps steps, and to m_b / (2 c) for the explicit contact damping c
  // (binds only far above the film's ≈ 20 N·s/m); then rounded so that an integer number of
  // steps makes one output sample. 5 µs: the 12 kHz record then takes 18 steps per sample for the
  // 6205 (the ball contact mode binds, below); the top retained ring mode (25 kHz) has
  // ω Δt ≤ 0.79 at this cap.
  double max_step_s = 5e-6;
  int defect_steps = 8;
  // A curvature-limited pit whose largest drop min(h, l²/(8 R_x)) is below this, µm, does
  // not shorten the step: 5 nm is < 1 % of the balls' static Hertz approach under the rotor
  // weight (≈ 0.7 µm), so such a pit hardly changes the contact, and resolving its passage
  // (l = 0.001 mm: 0.6 µs) would cost 20× the run time. 0 = always resolve.
  double defect_resolution_min_drop_um = 0.005;
  // Steps per period of the fastest oscillation actually present: the highest retained ring
  // mode, or a ball between its two Hertz contacts linearised at twice the static peak ball
  // load (bearing_model.cc). Central difference is stable for ω Δt < 2 (period > π steps);
  // 6 steps gives ω Δt = 1.05 at that reference load, a factor 1.9 below the limit. The
  // contact frequency grows only as F^(1/6), so the limit is reached at ≈ 2⁶/1.05⁶ ≈ 48×
  // the reference load; the 2 mm pits' impacts peak at ≈ 6× (≈ 280 N for the 6205 under its
  // rotor weight, measured ω Δt = 1.36). Against a 6.7× finer step the 12 kHz record
  // keeps its RMS within 2.5 % and its 500-Hz band spectrum within 0.7 dB
  // (step_convergence_test). The old default, 10, cost 1.6× the CPU.
  int mode_steps = 6;
  // Start-up transient simulated and discarded before the record, s. The state starts at
  // the static equilibrium, so only the ring's settling (few ms) must die out.
  double transient_s = 0.05;
  // Anti-alias decimation filter: pass band up to pass_fraction · fs_out, stop band from
  // stop_fraction · fs_out with stop_attenuation_db (Kaiser-window FIR).
  double antialias_pass_fraction = 0.4;
  double antialias_stop_fraction = 0.5;
  double antialias_attenuation_db = 80;

  bool IsValid(std::string* error) const;
  // Every field equal (StructureCache's key).
  bool operator==(const SimulatorOptions&) const = default;
};

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_SIM_SIMULATOR_OPTIONS_H_
