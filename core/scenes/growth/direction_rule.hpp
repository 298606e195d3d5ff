#pragma once
/// The direction rule of a growing root tip (physics.md §6): the tip chooses, among candidate
/// headings, the one of least cost; the root follows the path its tip made.
///
/// * Candidates. Headings within ±θ_max (`DirectionRule::maxTurn`) of the last segment's
///   direction t̂₀, in a fixed order: first the free-growth heading t̂_f (below), then t̂₀, then
///   in 2D a fan t̂₀ turned by +kΔ, −kΔ (k = 1..m, Δ = θ_max/m, m = `candidates`); in 3D rings
///   at polar angles kΔ around t̂₀, ring k with 6k azimuths starting towards gravity (or a fixed
///   perpendicular when t̂₀ ∥ ĝ).
/// * Free growth. Without soil the tip follows the sine law of root gravitropism,
///   dφ/dx = −σ_g·sin φ (φ the angle between t̂ and ĝ, σ_g in rad/m), integrated exactly over
///   one segment s: tan(φ'/2) = tan(φ/2)·exp(−σ_g·s). The turn is capped at θ_max.
/// * Impedance I(θ) [N, 2D: N/m] (measured by the grower, root_tip.cpp): the largest resistance
///   along the path the cap would take, projected on −t̂(θ) — the force the cap's own contacts
///   carry now, and the resistance probes of the cap's size meet half a segment and a segment
///   ahead. A probe's resistance is the contact law's normal spring F_n(δ) at each grain's
///   virtual overlap δ, projected on −t̂, but for the free grains it overlaps no more than the
///   packing around them holds them with: over the contacts of those grains with soil outside
///   the set and with walls, the parts of the contact forces that push them back along −t̂. A
///   body that cannot move (a fixed stone) resists with its full spring.
///   Departure from physics.md §6, which adds the springs and the forces the grains carry: the
///   bare springs would rank nothing — a virtual overlap of a segment ahead is of the order of
///   the grain size, and its spring force (≈ 1e5 N/m for mm grains at E* = 50 MPa) exceeds the
///   growth force (≈ 2e3 N/m) in every direction — so they are capped. The cap is the set's
///   hold, not each grain's: with each grain capped by the forces it carries (Σ|F|), a probe
///   counted a force chain once per grain along it and the cap's own push once per grain in
///   front of it, and read 5,000 N/m straight ahead of a 6 mm cap that was pushing 1,600 N/m
///   (F_g = 2,400 N/m); every root then turned aside from its own push at every node
///   (RootGrowthInSoil: tortuosity 1.03, the soil beside it loosened, stress ratio 0.88). The
///   set's hold balances the cap's push (what the cap pushes, the packing holds), so straight
///   ahead of a pushing cap the probe reads about the force on the cap, and elsewhere what the
///   packing carries there.
/// * Density factor (off by default, `DirectionRule::densityExponent` C2 > 0): the free grains'
///   part of a probe's reading is multiplied by exp(C2·min(D_r, 1)), the density dependence of a
///   sand's cone resistance at a given stress (q_c = C0·σ'^C1·exp(C2·D_r), Baldi et al. 1986;
///   Jamiolkowski et al. 1985), D_r the relative density of the window of radius d (the next
///   node's diameter) centred r_cap + d ahead of the cap along the candidate, between the
///   grading's loosest and densest solid fractions (packingLimits). The cap's own force and
///   fixed bodies are not scaled. It does not make a root take a loose channel in rhizo's
///   cohesionless soil (tests/bench/README.md "Least resistance"), hence off.
/// * Cost C(θ) = I(θ)/F_g + β_b·α(θ)², α the angle between t̂(θ) and t̂_f. The second term is
///   the bending energy of turning a growing zone of stiffness EI_tip over one segment,
///   EI_tip·Δθ²/(2s), in units of the growth work F_g·s of that segment, measured from the
///   free-growth heading: expanded, β_b·(Δθ − Δθ_g)² = β_b·Δθ² − 2β_b·Δθ_g·Δθ + const is a
///   bending term β_b = EI_tip/(2·F_g·s²) plus a gravitropic term linear in Δθ_g ≈ σ_g·s·sin φ,
///   so that without soil the least cost is the sine law exactly, at any stiffness, and against
///   soil a stiffer or thicker root (larger β_b) keeps both its heading and its gravitropism.
///   EI_tip = η·E·Ī: Ī of the root's bonds at the next node's radius, E the root's Young's
///   modulus (RootMaterial.bond.modulus; the bonds carry Ē* = E·d/s so that the overlapping
///   chain's EI is the root's, root_spec.hpp), η = `growingZoneStiffness` (root_spec.hpp gives
///   its default and source).
/// * Choice. The least-cost candidate among the passable ones (I < F_g), else — the probe
///   estimates, the cap's motion decides — the least-cost one of all. A cost within a relative
///   1e-12 of the best is a tie, which goes to the earlier candidate in the fixed order (never
///   to alternating sides). After a stall the grower re-chooses with the fan centred on the
///   heading the cap stalled on and without the headings it has stalled on since it last moved,
///   so that a tip pressed against an obstacle turns further at each re-choice, towards the side
///   that resists less, and slides round it (root_growth.hpp).
/// * Defaults (DirectionRule in root_spec.hpp, each with its reasoning there):
///   - σ_g = 40 rad/m: a root deflected by 30° is back within 10° of gravity after
///     ln(tan 15°/tan 5°)/σ_g = 28 mm of free growth ("a few centimetres", issue 15); real
///     primary roots reorient faster still, within millimetres of growth (Su, Gibbs, Jancewicz
///     & Masson 2017, Curr. Biol. 27:R964).
///   - θ_max = 0.35 rad per decision: over s = 0.6 d a radius of curvature of 1.7 d, as sharp as
///     roots turn at a hard interface (Bengough et al. 2011, J. Exp. Bot. 62:59).
///   - m = 7 candidate steps a side (0.05 rad): a channel of 1.5 diameters one segment ahead
///     spans ≈ 0.9 rad, so many candidates fall in it.
///   - η = 0.1: the growing zone is turgor-supported tissue much softer than the mature root
///     the bond modulus stands for (Kolb, Legué & Bogeat-Triboulot 2017, Phys. Biol.
///     14:065004); no measurement fixes η, 0.1 is rhizo's calibration by issue 15's stiffness
///     tests.
///   - p_g = 0.8 MPa: real roots' maximum growth pressure is 0.5–1 MPa (physics.md §6).

#include <cstdint>
#include <span>
#include <vector>

#include "core/math/vec.hpp"
#include "core/scenes/growth/root_spec.hpp"

namespace rhizo {

/// The free-growth heading after one segment `segment` [m] from `previous`: the sine law of
/// gravitropism with sensitivity `gravitropism` [rad/m] towards `gravity` (zero: no turn),
/// integrated exactly, the turn capped at `maxTurn` [rad].
template <int D>
Vec<D> freeGrowthHeading(const Vec<D>& previous, const Vec<D>& gravity, double gravitropism,
                         double segment, double maxTurn) noexcept;

/// The candidate headings (unit vectors) in the rule's fixed order: `free` first, then
/// `previous`, then the fan (2D) or rings (3D) of rule.candidates steps out to rule.maxTurn.
template <int D>
std::vector<Vec<D>> candidateHeadings(const Vec<D>& previous, const Vec<D>& free,
                                      const Vec<D>& gravity, const DirectionRule& rule);

/// Angle between two unit vectors [rad], accurate for small angles.
template <int D>
double angleBetween(const Vec<D>& a, const Vec<D>& b) noexcept;

/// β_b = EI_tip / (2·F_g·s²) [-] from the growing zone's bending stiffness EI_tip [N·m², 2D:
/// N·m], the growth force F_g [N, 2D: N/m] and the segment length s [m].
double bendingCoefficient(double tipBendingStiffness, double growthForce, double segment) noexcept;

/// The outcome of a least-cost choice.
struct HeadingPick {
    std::int32_t index;  ///< chosen candidate, −1 when none is eligible
    double cost;         ///< C at the chosen candidate [-]
    bool passable;       ///< I < F_g at the chosen candidate
};

/// Pure core of the rule: candidate k has impedance `impedance[k]` [N, 2D: N/m] and angle
/// `offFree[k]` [rad] from the free-growth heading; `excluded[k]` ≠ 0 removes it (headings the
/// cap already stalled on). Returns the least C = I/F_g + β_b·α² among the passable eligible
/// candidates; if there is none, among all eligible ones; index −1 when none is eligible.
HeadingPick leastCostHeading(std::span<const double> impedance, std::span<const double> offFree,
                             std::span<const std::uint8_t> excluded, double growthForce,
                             double bending) noexcept;

/// The area (2D) [m²] or volume (3D) [m³] two disks or balls of radii `a`, `b` [m] with centres
/// `distance` [m] apart share: 0 apart, the smaller one whole when it lies inside the other.
template <int D>
double sharedMeasure(double a, double b, double distance) noexcept;

/// The area (2D) [m²] or volume (3D) [m³] of a disk or ball of radius `r` [m].
template <int D>
double ballMeasure(double r) noexcept;

/// The solid fraction [-] of the window (2D: disk, 3D: ball) of radius `window` [m] at `centre`
/// [m]: the area (volume) the grains `members` (indices into `position` [m] and `radius` [m])
/// share with it, over its own, at most 1 (the overlap of two touching grains, a few 1e-3 of a
/// radius, is counted twice).
template <int D>
double windowSolidFraction(std::span<const Vec<D>> position, std::span<const double> radius,
                           std::span<const std::int32_t> members, const Vec<D>& centre,
                           double window) noexcept;

/// Relative density D_r = (e_max − e)/(e_max − e_min) [-] of a packing of solid fraction `solid`
/// (void ratio e = (1 − φ)/φ) between the loosest φ_min = `loosest` and the densest φ_max =
/// `densest` packings of its grading (0 < φ_min < φ_max < 1): 0 at φ_min, 1 at φ_max, < 0 for a
/// looser region (−∞ for an empty one: `solid` ≤ 0).
double relativeDensity(double solid, double loosest, double densest) noexcept;

/// The cone-resistance density factor exp(C2·min(D_r, 1)) [-] (`exponent` = C2, `relative` =
/// D_r): the penetration resistance of a sand at a given stress relative to that of its
/// loosest packing (q_c = C0·σ'^C1·exp(C2·D_r), Baldi et al. 1986). D_r above 1 (a window
/// denser than the grading's densest packing: a grain-scale fluctuation) counts as 1.
double densityFactor(double relative, double exponent) noexcept;

/// The loosest and densest solid fractions the rule takes: its own, or where it leaves them 0
/// the dimension's defaults (root_spec.hpp, DirectionRule::loosestSolidFraction).
struct PackingLimits {
    double loosest;  ///< φ_min [-]
    double densest;  ///< φ_max [-]
};
template <int D>
PackingLimits packingLimits(const DirectionRule& rule) noexcept;

}  // namespace rhizo
