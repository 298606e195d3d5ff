#pragma once
/// The reference pullout scene shipped with rhizo: the lab-scale set-up of the reference study
/// (physics.md, "A micromechanical study of root-soil interaction: growth patterns and pullout
/// resistance", RootS2025) as a scene definition — the specimen, growth and pullout specs that
/// the benchmark (`rhizo-pullout-reference`) and the example programs run, and that the service
/// turns into a spec file. A scene definition only: nothing here runs a simulation.
///
/// Given by the study (physics.md's table): 2D (plane strain, disks of unit thickness), a rigid
/// box of 0.6 m × 0.4 m, soil particle diameters 1.5–2.5 mm, density 1800 kg/m³, porosity 0.20
/// (area-based), "no extra damping", a root of 10 mm diameter with tensile strength σ̄_c =
/// 10 MPa grown into it, then pulled; reported result: pullout strength 9.21 MPa, sliding out.
///
/// Left open by the study, rhizo's choice (physics.md's typical values; the defaults of
/// specimen.hpp and root_spec.hpp unless stated):
/// | parameter                         | value                                                  |
/// |-----------------------------------|--------------------------------------------------------|
/// | soil E*, κ*                       | 100 MPa, 2                                             |
/// | soil μ, μ_r                       | 0.5, 0.2                                               |
/// | damping                           | contact dashpots β_n = β_s = 0.15; local damping 0.7   |
/// |                                   | during specimen preparation only, 0 for growth and pull|
/// | walls                             | frictionless; the lid a zero-stress servo (free        |
/// |                                   | surface) during growth and pull — see `lid`; options   |
/// |                                   | `surcharge` and `confiningStress` for servo boundaries |
/// | root bond Ē*, κ̄*                  | 100 MPa, 2.5                                           |
/// | bond c̄, φ̄, λ                      | c̄ = σ̄_c = 10 MPa, 0, 1                                 |
/// | root density                      | 1000 kg/m³                                             |
/// | root–soil μ, μ_r                  | 0.4, 0.1                                               |
/// | growth pressure p_g               | 0.8 MPa                                                |
/// | node spacing                      | 6 mm (0.6 d)                                           |
/// | root length (grown)               | 40 mm, vertical, from the surface at mid-width         |
/// | elongation rate                   | 0.02 m/s                                               |
/// | pull                              | vertical at the anchored top node, 0.005 m/s, to 10 mm,|
/// |                                   | samples every 0.1 mm (quasi-static: at 0.01 m/s the    |
/// |                                   | inertial number was 8.4e-4–1.01e-3, at 0.05 m/s 5e-3)  |
/// The study's strength, two readings (PulloutResult::strengthWidth, strengthSection; the
/// service's metrics `pullout_strength_width_pa`, `pullout_strength_section_pa`). They differ
/// by d·t / (π d²/4) = 127 for d = 10 mm, t = 1 m:
///   (A) the 2D force per unit thickness over the root's width, peak / (d·t): 9.21 MPa is
///       92.1 kN/m;
///   (B) the force of the unit-thickness model over the circular section a lab root has,
///       peak·t / (π d²/4): 9.21 MPa is 723 N (per metre of the slice).
/// The study most likely used (B), and the scene is calibrated against it:
/// - it is root mechanics' usual definition (peak pull force over π d²/4), and 723 N is a
///   plausible lab pull force for a 10 mm root (its break force σ_c π d²/4 is 785 N);
/// - the stresses of its box allow (B) and exclude (A). With a root over most of the 0.4 m depth
///   (L ≈ 0.2 m) the 2D slip capacity 2Lτ_i gives τ_i = 723 / 0.4 = 1.8 kPa under (B), i.e.
///   σ_n = τ_i/μ = 4.5 kPa at μ = 0.4 — the geostatic stress of the bulk unit weight
///   (0.8 × 1800 kg/m³ × g = 14.1 kPa/m: 1.4 kPa mean over 0.2 m, 5.6 kPa at 0.4 m) raised 3–4×
///   by the growth's compaction (the 0.3 m root raised the near-root mean stress 4–5×, to
///   ≈ 10 kPa). Under (A), τ_i = 92.1 kN/m / 0.4 m = 230 kPa needs σ_n ≈ 580 kPa along the whole
///   root: 100× what the box holds, and near the growth pressure (0.5–1 MPa) that a free
///   surface sheds as heave;
/// - rhizo's 40 mm root gives 31.6 N/m, 0.40 MPa under (B); shaft resistance grows as L² under a
///   free surface, so at L = 0.2 m the estimate was ×25, 790 N/m = 10 MPa under (B).
/// Calibration status (tests/bench/README.md, "Session 16"): **not calibrated yet**. At the
/// study's scale (the root grown to 0.2 m at 0.1 m/s and p_g 3 MPa, pulled at 0.005 m/s, every
/// pull sliding out) the lid during growth and pull decides: the free surface gives 273.9 N/m
/// (seed 1), a 3 kPa lid 1976 N/m (seed 1), a 1 kPa lid 627 ± 64 N/m (mean ± standard error of
/// seeds 1–4): 7.99 ± 0.82 MPa under (B), 13 % below 9.21 MPa, so 9.21 MPa lies at ≈ 1.25 kPa
/// (tests/studies/reference/growth_0.2m.json and pullout_0.2m.json hold the 1 kPa scene). The
/// peak scatters 20 % from seed to seed, and two replicas of one seed's pull by up to 39 %: a
/// mean within ±10 % needs ≈ 16 seeds, and the rate check many replicas per seed. The
/// contact dashpots (β = 0.15) add a rate-dependent part: without them during the pull (the
/// study's "no extra damping") the four seeds' mean falls to 551 N/m at 0.005 m/s. Earlier,
/// for the 40 mm root: root–soil friction 0.4 → 0.7 raised the peak by 14 % (0.24 m box, 5 kPa
/// boundaries); 114–140 N/m with the free surface (p ≈ 2–6 kPa), 370–990 N/m with 5 kPa servo
/// boundaries (p ≈ 7–10 kPa), always sliding out, as the study reports.
///
/// The study's whole box (scale 1) runs with the soil far from the root dormant
/// (core/scenes/specimen/dormant_soil.hpp), through the stages of
/// core/scenes/reference/reference_run.hpp: `rhizo-demo --reference` (the example program) and
/// `rhizo-pullout-domain` (the domain-size check of the dormant margin, tests/bench/README.md,
/// session 7). Growth and pull at a margin of 0.08 m (≈ 4,900 of the 59,992 disks active):
/// peak 31.5 ± 0.7 N/m over three replicas, +2.2 % ± 2.9 % of the 30.8 ± 0.5 N/m at 0.12 m (≈ 9,800
/// active); 0.0032 MPa under (A), 0.40 MPa under (B), sliding out; 25 min for specimen, growth and
/// pull on 1 thread. A margin of 0.04 m is too small (+42 %). Replicas: the same pull with every
/// grain's velocity disturbed by ≤ 1e-6 m/s, which measures how far the pull's chaos alone moves
/// the peak (2–5 % at ≥ 0.06 m).
///
/// The reduced box: `scale` multiplies both sides of the study's box (0.6 m × 0.4 m); `width`,
/// when > 0, overrides the width alone (domain-size checks: same root, two widths). The root,
/// the pull and the soil stay the same; the root is seeded at mid-width just below the lid.
/// A box must be at least 10 grain diameters wider than the root and deeper than the root by
/// 10 grain diameters (validateReferenceScene).

#include "core/scenes/growth/root_spec.hpp"
#include "core/scenes/pullout/pullout.hpp"
#include "core/scenes/specimen/specimen.hpp"

namespace rhizo {

/// The dormant margin the scene runs at [m]: the soil beyond this of the root is frozen
/// (dormant_soil.hpp; +2.2 % ± 2.9 % on the peak against 0.12 m, tests/bench/README.md session
/// 7). `rhizo-demo --reference`'s default, and fidelity_knobs.dormant_margin_m of the scene's
/// spec files (tests/studies/reference/).
inline constexpr double kReferenceDormantMargin = 0.08;

struct ReferenceSceneOptions {
    double scale = 1.0;        ///< of the study's box (0.6 m × 0.4 m) [-], in (0, 1]
    double width = 0.0;        ///< box width override [m]; 0 = scale × 0.6 m
    double rootLength = 0.04;  ///< length the root is grown to [m]
    /// Growth pressure p_g [Pa], > 0: the axial stress the tip pushes with (RootSpec's
    /// rule.growthPressure; 0.8 MPa its default). The 10 mm root stops in the reference soil at
    /// ≈ 0.17 m at 0.8 MPa and reaches 0.3 m at 3 MPa (tests/bench/README.md, session 5).
    double growthPressure = 0.8e6;
    /// Elongation rate of the tip [m/s], > 0 (RootSpec::elongationRate; 0.02 the scene's). The
    /// growth's step budget scales with rootLength / elongationRate (2 M steps per 40 mm at
    /// 0.02 m/s, never fewer than 2 M). Faster growth is cheaper and more dynamic: its inertial
    /// number grows in proportion (tests/bench/README.md, "Rates").
    double elongationRate = 0.02;
    double pullVelocity = 0.005;  ///< of the clamp [m/s], > 0 (quasi-static: see the table)
    double pullDistance = 0.01;   ///< the clamp's travel [m], > 0 (PulloutSpec::maxDisplacement)
    /// Lid stress during growth and pull [Pa], ≥ 0: 0 = the study's free surface; > 0 an
    /// overburden that fixes the vertical stress whatever the box width (domain-size checks).
    double surcharge = 0.0;
    /// Isotropic stress the specimen is prepared under [Pa], ≥ 0, held by servo walls (the high
    /// x wall and the lid) in the final preparation cycles; the side wall then keeps its servo
    /// (`side`) and the lid becomes the `surcharge` servo. 0 = prepared in the rigid box, which
    /// leaves a locked-in stress that depends on the box (tests/bench/README.md).
    double confiningStress = 0.0;
    int threads = 1;         ///< of the specimen preparation (and the World it returns)
    std::uint64_t seed = 1;  ///< of the specimen
};

struct ReferenceScene {
    SpecimenSpec<2> specimen;
    GrowthSpec<2> growth;  ///< one root, roots[0]
    PulloutSpec<2> pullout;
    /// The lid (wall 3, the high-y wall of the specimen's box) during growth and pull: a servo
    /// at `lid.targetStress` (0: a free surface that lets the soil heave as the root grows; in a
    /// small rigid box the growing root compacts the whole specimen to ≈ 10⁵ Pa).
    ServoSettings lid;
    /// The lid during the pull: the same free surface, its speed cap raised to twice the pull
    /// velocity, so that the soil the root drags up is not squeezed against a lid that cannot
    /// follow it (with the growth's cap of 0.01 m/s the peak of the 0.12 m box was 16 kN/m, not
    /// 114 N/m: the dragged-up soil jammed between the root and the lid).
    ServoSettings pullLid;
    std::size_t lidWall = 3;  ///< the stages find it by its normal (stage_boundary.hpp)
    /// The high-x wall during growth and pull: after a confined preparation
    /// (options.confiningStress > 0) a servo at that stress, so that the stress around the root
    /// does not depend on the box width; otherwise rigid (disabled).
    ServoSettings side;
    std::size_t sideWall = 1;  ///< the stages find it by its normal (stage_boundary.hpp)
};

/// The reference scene at the given options (see the file comment for every value).
ReferenceScene referenceScene(const ReferenceSceneOptions& options = {});

/// Checks the options and the scene's specs (validateSpecimenSpec, validateGrowthSpec against
/// the box, validatePulloutNumbers) and that the box holds the root with the margins above;
/// kInvalidArgument names the field ("reference.scale = 2: must be in (0, 1]").
Status validateReferenceScene(const ReferenceSceneOptions& options);

}  // namespace rhizo
