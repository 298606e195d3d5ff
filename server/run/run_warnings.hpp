#pragma once
/// The warnings the runners raise (JobWarning, job_record.hpp): their stable codes, the limits
/// they compare against and why those limits, and the short number format of their messages.
/// proto/rhizo/v1/jobs.proto (message Warning) documents each code for clients.
/// Thread-safety: constants and pure functions.

#include <cstdio>
#include <string>

#include "server/jobs/job_record.hpp"

namespace rhizo::server::warnings {

inline constexpr const char* kNotQuasiStatic = "not_quasi_static";
inline constexpr const char* kServoOffTarget = "servo_off_target";
inline constexpr const char* kRootShort = "root_short";
inline constexpr const char* kPlaneNotCrossed = "plane_not_crossed";
inline constexpr const char* kWithinChaosFloor = "within_chaos_floor";
inline constexpr const char* kShearBoxSmall = "shear_box_small";
inline constexpr const char* kGrainsEscaped = "grains_escaped";

/// Reasons of kRootShort.
inline constexpr const char* kStepBudget = "step_budget";
inline constexpr const char* kStoppedBySoil = "stopped_by_soil";
inline constexpr const char* kBox = "box";

/// Reasons of kShearBoxSmall.
inline constexpr const char* kWidth = "width";
inline constexpr const char* kHeight = "height";

/// Smallest box width and height, in diameters of the largest grain, of a direct shear whose
/// peak means something: ASTM D3080 (direct shear of soils) asks for a specimen at least 10
/// largest grains wide and 6 thick. Below them a few force chains carry the whole box (a 10-grain
/// box of 94 disks collapsed a whole grain layer at a time, the platen's stress swinging by 67 %
/// under a velocity servo) and the peak is a property of those chains, not of the soil.
inline constexpr double kMinShearWidthInGrains = 10.0;
inline constexpr double kMinShearHeightInGrains = 6.0;

/// Largest normal_stress_error (max |σ − σ_n|/σ_n over the samples) [-] a shear may have before
/// it warns: a frictional soil's strength is ∝ σ_n, so a 5 % error moves the peak by up to 5 %,
/// the top of the replicas' spread of a peak (tests/bench/README.md, session 7: 2–5 %); beyond it
/// the servo, not the soil, decides the difference between two shears.
inline constexpr double kServoTolerance = 0.05;

/// Fraction of the control's peak shear [-] within which a rooted shear's reinforcement is
/// noise: the spread of a peak over replicas that differ by a 1e-6 m/s disturbance only
/// (tests/bench/README.md, session 7: standard errors 2–3 %, replicas within ±4 %), taken at the
/// top of that range.
inline constexpr double kChaosFloorFraction = 0.05;

/// Largest inertial number I = (v_e/d)·d_g·√(ρ_g/p) [-] of a growth before it warns
/// not_quasi_static: the pullout's arithmetic (core/scenes/pullout/pullout_analysis.hpp) with the
/// elongation rate v_e for the pull velocity, d the root's diameter, d_g, ρ_g and p the
/// specimen's mean grain diameter, grain density and mean stress. The limit is where the μ(I)
/// rheology of dense granular flow (Jop, Forterre & Pouliquen 2006, Nature 441: μ_s = tan 20.9°,
/// μ_2 = tan 32.76°, I_0 = 0.279; μ(I) = μ_s + (μ_2 − μ_s)/(I_0/I + 1)) raises the soil's
/// friction by 5 % of μ_s, the replicas' spread (kChaosFloorFraction), at I = 0.022: beyond it
/// the resistance the tip meets, and with it the length and the path, depend on how fast the
/// root grows. Measured (tests/bench/README.md, "Rates"): a 3 mm root's growth work is flat up to
/// I = 0.009 and 2.2 × that at 0.023. (The pullout's limit, 1e-3 from physics.md, is stricter:
/// its peak is already inflated 41 % at I = 8e-3.)
inline constexpr double kGrowthQuasiStaticLimit = 0.02;

/// A number in 4 significant digits, for messages.
inline std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

}  // namespace rhizo::server::warnings
