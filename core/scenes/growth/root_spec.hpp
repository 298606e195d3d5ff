#pragma once
/// Specs of growing roots (physics.md §6). Defaults are rhizo's documented choices where the
/// reference study gives none (physics.md's table): root density 1000 kg/m³, bond modulus
/// 100 MPa, κ̄* 2.5, cohesion = tensile strength, φ̄ = 0, λ = 1, root–soil friction 0.4, rolling
/// friction 0.1, growth pressure 0.8 MPa, elongation rate 0.02 m/s, segment length 0.6·d (so
/// next-but-one nodes of a straight root do not touch).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "core/base/status.hpp"
#include "core/bonds/parallel_bond_law.hpp"
#include "core/contact/contact_params.hpp"
#include "core/math/vec.hpp"

namespace rhizo {

/// The root's material. `bond.modulus` is the root's Young's modulus E, not its bonds' Ē*: the
/// nodes overlap, so a bond spans s, not the R1 + R2 = d its normal spring k̄_n = Ē*/(R1 + R2)
/// is written for (parallel_bond_law.hpp). A chain of n = L/s bonds in series pulls with
/// k̄_n·Ā/n = Ē*·Ā·s/(d·L) and bends with k̄_n·Ī·s = Ē*·Ī·s/d per unit curvature: at s = 0.6 d the
/// bare Ē* would give a root 0.6 × as stiff, axially and in bending. GrowthRun gives the root's
/// bonds Ē* = E·d/s (d the root's diameter at its base, s its segment length), so that the chain
/// has E·Ā/L and E·Ī, with Ā = 2R = d, Ī = (2/3)R³ = d³/12 per metre in 2D and Ā = πd²/4,
/// Ī = πd⁴/64 in 3D: the root's own section. Where the root has tapered to d' < d the chain is
/// d/d' × stiffer than E (its bonds are shorter than d but the spacing is still s); a lateral
/// (d and s both × the diameter ratio) keeps the ratio. The shear springs follow Ē* (k̄_s =
/// k̄_n/κ̄*). The strength (σ̄_c, c̄ over Ā) does not depend on Ē*.
struct RootMaterial {
    double density = 1000.0;  ///< [kg/m³] of the root (the chain's mass: root_growth.hpp)
    BondParams bond{};  ///< E 100 MPa (see above), κ̄* 2.5, σ̄_c 10 MPa, c̄ 10 MPa, φ̄ 0, λ 1
    double soilFriction = 0.4;         ///< root–soil μ [-]
    double soilRollingFriction = 0.1;  ///< root–soil μ_r [-]
};

/// How the tip chooses its next heading (direction_rule.hpp explains the formulation).
struct DirectionRule {
    /// σ_g [rad/m], ≥ 0: the sine law's sensitivity, dφ/dx = −σ_g·sin φ. At the default a root
    /// deflected by 30° comes back within 10° of gravity after ln(tan 15°/tan 5°)/σ_g = 28 mm
    /// of free growth ("a few centimetres", issue 15). Gravistimulated primary roots of maize
    /// and Arabidopsis reorient through most of 90° within hours while growing about a
    /// millimetre an hour, i.e. within millimetres of growth (review: Su, Gibbs, Jancewicz &
    /// Masson 2017, Curr. Biol. 27:R964): real σ_g is larger still; the default keeps σ_g·s
    /// (0.1–0.5 rad for the model's 4–20 mm roots at s = 0.6 d) below θ_max.
    double gravitropism = 40.0;
    double growthPressure = 0.8e6;  ///< p_g [Pa]: maximum axial stress the tip can push with
    /// θ_max [rad] per decision, (0, π/2]: the widest candidate turn. 0.35 rad over s = 0.6 d is
    /// a radius of curvature of 1.7 d, as sharp as roots turn where they meet a hard interface
    /// (review: Bengough et al. 2011, J. Exp. Bot. 62:59); a tip that stalls turns on from the
    /// stalled heading at each re-choice.
    double maxTurn = 0.35;
    /// m ∈ [1, 32]: candidate steps on each side (2D: 2m + 2 headings, a step of θ_max/m; 3D:
    /// m rings of 6k azimuths, 3m(m + 1) + 2 headings). 7 steps of 0.05 rad (2.9°): a channel of
    /// 1.5 diameters seen one segment (0.6 d) ahead spans ≈ 0.9 rad, many candidates.
    std::int32_t candidates = 7;
    /// η = E_tip/Ē* [-], > 0: the growing zone's bending modulus as a share of the root's bond
    /// modulus, EI_tip = η·Ē*·Ī in the bending cost (direction_rule.hpp). The growing zone
    /// behind the cap is turgor-supported tissue, much softer than the mature root the bond
    /// modulus stands for (tens to hundreds of MPa in tension; review: Kolb, Legué &
    /// Bogeat-Triboulot 2017, Phys. Biol. 14:065004). No measurement fixes η; 0.1 (E_tip =
    /// 10 MPa at the default Ē*) is rhizo's calibration by issue 15's tests: a 4 mm root of
    /// 3 MPa follows the soil's weak paths, one of 300 MPa keeps its heading.
    double growingZoneStiffness = 0.1;
    /// Re-choices in a row without the cap moving at all before the root stops there, short of
    /// its total length (the soil resisted more than the growth force along every heading it
    /// tried), ≥ 1.
    std::int32_t deflectLimit = 20;
    /// C2 [-], ≥ 0: how the impedance ahead grows with the soil's relative density D_r at a
    /// given stress, the probes' reading × exp(C2·D_r) (direction_rule.hpp). A sand's cone
    /// resistance is q_c = C0·σ'^C1·exp(C2·D_r): C2 = 2.41 for normally consolidated Ticino
    /// sand (Baldi et al. 1986, in Lunne, Robertson & Powell 1997, Cone Penetration Testing,
    /// §5.2; 2.4–2.9 over the calibration-chamber sands of Jamiolkowski et al. 1985).
    /// 0 (the default): off, the rule of rhizo 0.5.0. Not on by default because, at 2.41, it does
    /// not make a root take a loose channel (issue 15 test 1, tests/bench/README.md "Least
    /// resistance"): under servo confinement the channel's shrunk grains re-pack to the dense
    /// soil's solid fraction before the root reaches them, and behind rigid walls the soil under
    /// an arched channel carries no force for the factor to scale.
    double densityExponent = 0.0;
    /// φ_min, φ_max [-]: solid fractions of the loosest and densest packings of the soil's
    /// grading, which define D_r = (e_max − e)/(e_max − e_min) (e = (1 − φ)/φ the void ratio).
    /// 0 takes the dimension's default: 2D (area fractions) 0.776 and 0.815, measured with rhizo's
    /// specimen generator for its default grading (disks 1.5–2.5 mm, tests/bench/README.md
    /// "Least resistance"); 3D 0.555 (random loose packing, Onoda & Liniger 1990, Phys. Rev.
    /// Lett. 64:2727) and 0.64 (random close packing, Scott & Kilgour 1969, J. Phys. D 2:863).
    double loosestSolidFraction = 0.0;
    double densestSolidFraction = 0.0;  ///< see loosestSolidFraction
};

/// Radial expansion of a new node from `initialFraction` of its final radius to full size in
/// increments of `increment` × final radius, `relaxSteps` steps of relaxation after each, with
/// the radial strain per step capped at `maxStrainPerStep`.
struct ExpansionSchedule {
    double initialFraction = 0.5;   ///< (0, 1]
    double increment = 0.1;         ///< (0, 1]
    std::int32_t relaxSteps = 200;  ///< ≥ 0
    /// (0, 0.1]. The default keeps the radial speed ε·R/Δt near the elongation rate (≈ 0.03 m/s
    /// at R = 5 mm, Δt = 1.6 µs) so that expansion is quasi-static: faster expansion sends
    /// stress waves through the soil and, in loose soil, makes it collapse far from the root.
    double maxStrainPerStep = 1e-5;
};

/// Lateral roots (root-architecture rules): none within `basalZone` of the base, then one every
/// `spacing`, none within `apicalZone` of the growing tip; insertion angle to the parent's axis.
struct Branching {
    bool enabled = false;
    double basalZone = 0.02;           ///< [m]
    double spacing = 0.02;             ///< [m], > 0
    double apicalZone = 0.02;          ///< [m]
    double insertionAngle = 1.2;       ///< [rad], in (0, π)
    std::int32_t maxOrder = 1;         ///< laterals of order > maxOrder are not made
    double lateralLength = 0.03;       ///< [m]
    double diameterRatio = 0.5;        ///< lateral / parent diameter at the branch point, (0, 1]
    double lateralGravitropism = 0.5;  ///< σ_g of laterals [rad/m]
};

template <int D>
struct RootSpec {
    /// Position of the first node [m]. Unset: GrowthRun::start places it at rootSeedNear (the
    /// widest pore near the top of the world it starts in, root_seed.hpp) — the one rule for a
    /// root without a seed.
    std::optional<Vec<D>> seed;
    Vec<D> direction = -Vec<D>::Unit(D - 1);  ///< initial heading (normalised)
    double diameter = 0.01;                   ///< [m] at the base
    double taper = 0.0;                       ///< diameter decline per metre of length [m/m], ≥ 0
    double segmentLength = 0.006;             ///< node spacing s [m], > 0 (0.6 d for the default d)
    double totalLength = 0.1;                 ///< [m]
    /// Speed of the tip cap while the soil lets it advance [m/s]. Real roots grow at mm/h; the
    /// default keeps the push quasi-static for mm-sized grains at kPa stresses (inertial number
    /// I = (v/d_root)·d_grain·√(ρ/p) ≈ 3e-3 at d_root = 10 mm, d_grain = 2 mm, p = 5 kPa).
    double elongationRate = 0.02;
    RootMaterial material;
    DirectionRule rule;
    ExpansionSchedule expansion;
    Branching branching;
    bool anchorBase = true;  ///< the first node is held fixed (prescribed, v = 0)
};

template <int D>
struct GrowthSpec {
    std::vector<RootSpec<D>> roots;
    double maxTimeStep = 1e-5;  ///< upper bound of Δt [s]; Δt adapts to the critical step
    /// Direction gravitropism turns towards (normalised); independent of the world's body force
    /// so that growth can be tested without gravity.
    Vec<D> gravitropismDirection = -Vec<D>::Unit(D - 1);
    std::int64_t maxSteps = 2'000'000;  ///< step budget
    /// Stress on the soil surface during growth [Pa], ≥ 0. When > 0 the top wall (normal
    /// −e_{D−1}) becomes a servo platen holding it, so the soil can heave as the root displaces
    /// it (a closed rigid box would make the soil nearly incompressible); 0 leaves the walls as
    /// they are. 5 kPa ≈ the preparation stress of the specimens.
    double surcharge = 0.0;
};

/// Validates a growth spec against the world's box (lo, hi) [m]; names the field on error. A
/// seed is checked where one is given (an unset one is resolved, then checked, by
/// GrowthRun::start).
template <int D>
Status validateGrowthSpec(const GrowthSpec<D>& spec, const Vec<D>& boxLo, const Vec<D>& boxHi);

/// Checks root `index`'s seed `seed` [m] against the box (lo, hi); kInvalidArgument names
/// "growth.roots[index].seed[axis]".
template <int D>
Status validateRootSeed(std::size_t index, const Vec<D>& seed, const Vec<D>& boxLo,
                        const Vec<D>& boxHi);

}  // namespace rhizo
