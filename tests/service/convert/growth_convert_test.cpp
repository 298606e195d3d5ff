// The growth converter alone (no server): defaults filled, every field's range with the error's
// full message (the root's index in the path, the value, the unit, the allowed range), the
// roots against the specimen's box, the server's limits.
#include "server/convert/growth_convert.hpp"

#include <gtest/gtest.h>

#include "server/convert/spec_json.hpp"
#include "tests/service/convert/convert_cases.hpp"

namespace rhizo::server {
namespace {

using testing::kBad;
using testing::parseJson;

const std::vector<double> kGrowthBox = {0.025, 0.025};  // the specimen's box [m]
constexpr const char* kRoot = R"("diameter_m": 0.003, "total_length_m": 0.006)";

/// A growth of one root (kRoot) with `root`'s fields set over it, and `growth`'s on the growth.
v1::GrowthSpec growthOf(const std::string& root, const std::string& growth = "") {
    auto spec = parseJson<v1::GrowthSpec>("{" + growth + "}");
    auto& r = *spec.add_roots();
    r = parseJson<v1::RootSpec>(std::string("{") + kRoot + "}");
    r.MergeFrom(parseJson<v1::RootSpec>("{" + root + "}"));  // set scalars replace kRoot's
    return spec;
}

struct GrowthCase {
    const char* root;    ///< fields of roots[0]
    const char* growth;  ///< fields of the growth
    StatusCode code;
    const char* message;  ///< the whole message
};

// clang-format off
const GrowthCase kGrowthCases[] = {
    {R"("seed_m": [0.01])", "", kBad, "growth.roots[0].seed_m: needs 2 values (or none: a pore near the top)"},
    {R"("direction": [0, 0, -1])", "", kBad, "growth.roots[0].direction: needs 2 values"},
    {R"("direction": [0, 0])", "", kBad, "growth.roots[0].direction: must be finite and non-zero"},
    {R"("diameter_m": 0)", "", kBad, "growth.roots[0].diameter_m = 0 m: must be in (0, 0.0125] m"},
    {R"("diameter_m": 0.013)", "", kBad, "growth.roots[0].diameter_m = 0.013 m: must be in (0, 0.0125] m"},
    {R"("seed_m": [0.03, 0.01])", "", kBad, "growth.roots[0].seed_m[0] = 0.03 m: must be in (0, 0.025) m"},
    {R"("seed_m": [0.01, 0])", "", kBad, "growth.roots[0].seed_m[1] = 0 m: must be in (0, 0.025) m"},
    {R"("taper_m_per_m": -0.1)", "", kBad, "growth.roots[0].taper_m_per_m = -0.1 m/m: must be in [0, 0.5) m/m"},
    {R"("taper_m_per_m": 0.5)", "", kBad, "growth.roots[0].taper_m_per_m = 0.5 m/m: must be in [0, 0.5) m/m"},
    {R"("segment_length_m": 0)", "", kBad, "growth.roots[0].segment_length_m = 0 m: must be in (0, 0.006] m"},
    {R"("segment_length_m": 0.007)", "", kBad, "growth.roots[0].segment_length_m = 0.007 m: must be in (0, 0.006] m"},
    {R"("total_length_m": 11, "taper_m_per_m": 0)", "", kBad, "growth.roots[0].total_length_m = 11 m: must be in (0, 10] m"},
    {R"("total_length_m": 0.05)", "", kBad, "growth.roots[0].total_length_m = 0.05 m: a straight root along direction leaves the box after at most 0.0232 m from any seed the core may pick (no seed_m: the widest pore 0.6-2 diameters below the top); shorten it or give seed_m"},
    {R"("elongation_rate_m_per_s": 0)", "", kBad, "growth.roots[0].elongation_rate_m_per_s = 0 m/s: must be in (0, 10] m/s"},
    {R"("elongation_rate_m_per_s": 11)", "", kBad, "growth.roots[0].elongation_rate_m_per_s = 11 m/s: must be in (0, 10] m/s"},
    {R"("material": {"density_kg_per_m3": 0.5})", "", kBad, "growth.roots[0].material.density_kg_per_m3 = 0.5 kg/m³: must be in [1, 30000] kg/m³"},
    {R"("material": {"bond_modulus_pa": 0})", "", kBad, "growth.roots[0].material.bond_modulus_pa = 0 Pa: must be in (0, 1e+12] Pa"},
    {R"("material": {"bond_stiffness_ratio": 0})", "", kBad, "growth.roots[0].material.bond_stiffness_ratio = 0: must be in (0, 100]"},
    {R"("material": {"tensile_strength_pa": 0})", "", kBad, "growth.roots[0].material.tensile_strength_pa = 0 Pa: must be in (0, 1e+12] Pa"},
    {R"("material": {"cohesion_pa": 2e12})", "", kBad, "growth.roots[0].material.cohesion_pa = 2e+12 Pa: must be in (0, 1e+12] Pa"},
    {R"("material": {"soil_friction": -1})", "", kBad, "growth.roots[0].material.soil_friction = -1: must be in [0, 10]"},
    {R"("material": {"soil_rolling_friction": 11})", "", kBad, "growth.roots[0].material.soil_rolling_friction = 11: must be in [0, 10]"},
    {R"("rule": {"gravitropism_rad_per_m": -1})", "", kBad, "growth.roots[0].rule.gravitropism_rad_per_m = -1 rad/m: must be in [0, 1000] rad/m"},
    {R"("rule": {"growth_pressure_pa": 0})", "", kBad, "growth.roots[0].rule.growth_pressure_pa = 0 Pa: must be in (0, 1e+10] Pa"},
    {R"("rule": {"max_turn_rad": 0})", "", kBad, "growth.roots[0].rule.max_turn_rad = 0 rad: must be in (0, 1.5708] rad"},
    {R"("rule": {"max_turn_rad": 1.6})", "", kBad, "growth.roots[0].rule.max_turn_rad = 1.6 rad: must be in (0, 1.5708] rad"},
    {R"("rule": {"candidates": 0})", "", kBad, "growth.roots[0].rule.candidates = 0: must be in [1, 32]"},
    {R"("rule": {"candidates": 33})", "", kBad, "growth.roots[0].rule.candidates = 33: must be in [1, 32]"},
    {R"("rule": {"growing_zone_stiffness": 0})", "", kBad, "growth.roots[0].rule.growing_zone_stiffness = 0: must be in (0, 100]"},
    {R"("rule": {"deflect_limit": 0})", "", kBad, "growth.roots[0].rule.deflect_limit = 0: must be in [1, 1e+06]"},
    {R"("expansion": {"initial_fraction": 0})", "", kBad, "growth.roots[0].expansion.initial_fraction = 0: must be in (0, 1]"},
    {R"("expansion": {"increment": 1.5})", "", kBad, "growth.roots[0].expansion.increment = 1.5: must be in (0, 1]"},
    {R"("expansion": {"relax_steps": -1})", "", kBad, "growth.roots[0].expansion.relax_steps = -1: must be in [0, 1e+06]"},
    {R"("expansion": {"max_strain_per_step": 0.5})", "", kBad, "growth.roots[0].expansion.max_strain_per_step = 0.5: must be in (0, 0.1]"},
    {R"("branching": {"enabled": true, "basal_zone_m": -1})", "", kBad, "growth.roots[0].branching.basal_zone_m = -1 m: must be in [0, 10] m"},
    {R"("branching": {"enabled": true, "spacing_m": 0})", "", kBad, "growth.roots[0].branching.spacing_m = 0 m: must be in (0, 10] m"},
    {R"("branching": {"enabled": true, "apical_zone_m": 11})", "", kBad, "growth.roots[0].branching.apical_zone_m = 11 m: must be in [0, 10] m"},
    {R"("branching": {"enabled": true, "insertion_angle_rad": 4})", "", kBad, "growth.roots[0].branching.insertion_angle_rad = 4 rad: must be in (0, 3.14159) rad"},
    {R"("branching": {"enabled": true, "max_order": 6})", "", kBad, "growth.roots[0].branching.max_order = 6: must be in [1, 5]"},
    {R"("branching": {"enabled": true, "lateral_length_m": 0})", "", kBad, "growth.roots[0].branching.lateral_length_m = 0 m: must be in (0, 10] m"},
    {R"("branching": {"enabled": true, "diameter_ratio": 1.5})", "", kBad, "growth.roots[0].branching.diameter_ratio = 1.5: must be in (0, 1]"},
    {R"("branching": {"enabled": true, "lateral_gravitropism_rad_per_m": -1})", "", kBad, "growth.roots[0].branching.lateral_gravitropism_rad_per_m = -1 rad/m: must be in [0, 1000] rad/m"},
    {"", R"("max_time_step_s": 0)", kBad, "growth.max_time_step_s = 0 s: must be in (0, 0.01] s"},
    {"", R"("max_time_step_s": 0.02)", kBad, "growth.max_time_step_s = 0.02 s: must be in (0, 0.01] s"},
    {"", R"("max_steps": 0)", kBad, "growth.max_steps = 0: must be in [1, 1e+15]"},
    {"", R"("checkpoint_every_steps": -1)", kBad, "growth.checkpoint_every_steps = -1: must be in [0, 1e+15]"},
    {"", R"("surcharge_pa": -1)", kBad, "growth.surcharge_pa = -1 Pa: must be in [0, 1e+09] Pa"},
    {"", R"("lid": {"mode": "MODE_FREE_SURFACE", "max_speed_m_per_s": -1})", kBad, "growth.lid.max_speed_m_per_s = -1 m/s: must be in (0, 10] m/s"},
    {"", R"("lid": {"mode": "MODE_SERVO", "max_speed_m_per_s": 11})", kBad, "growth.lid.stress_pa = 0 Pa: must be in (0, 1e+09] Pa"},
    {"", R"("lid": {"mode": "MODE_FREE_SURFACE", "stress_pa": 5})", kBad, "growth.lid.stress_pa = 5 Pa: a free surface holds zero stress; give MODE_SERVO for a surcharge"},
    {"", R"("lid": {})", kBad, "growth.lid.mode: must be MODE_RIGID, MODE_SERVO or MODE_FREE_SURFACE (got 0)"},
    {"", R"("lid": {"mode": "MODE_FREE_SURFACE"}, "surcharge_pa": 5000)", kBad, "growth.lid: give lid or surcharge_pa, not both (a surcharge is lid.mode MODE_SERVO with lid.stress_pa)"},
    {"", R"("side": {"mode": "MODE_RIGID", "stress_pa": 1})", kBad, "growth.side.stress_pa = 1 Pa: a rigid wall holds no stress; leave it unset"},
    {"", R"("side": {"mode": "MODE_RIGID", "max_speed_m_per_s": 1})", kBad, "growth.side.max_speed_m_per_s = 1 m/s: a rigid wall does not move; leave it unset"},
    {"", R"("side": {"mode": "MODE_SERVO", "stress_pa": 2e9})", kBad, "growth.side.stress_pa = 2e+09 Pa: must be in (0, 1e+09] Pa"},
    {"", R"("max_steps": "60000000")", StatusCode::kResourceExhausted, "growth.max_steps = 6e+07: exceeds the server's limit of 50000000 steps (--max-steps)"},
};
// clang-format on

TEST(GrowthConvert, EveryOutOfRangeFieldIsRefusedNamingItsPathValueAndRange) {
    for (const GrowthCase& c : kGrowthCases) {
        v1::GrowthSpec spec = growthOf(c.root, c.growth);
        const Status s = resolveGrowth(spec, kGrowthBox, "growth", {});
        EXPECT_EQ(s.code(), c.code) << c.root << c.growth << ": " << s.message();
        EXPECT_EQ(s.message(), c.message) << c.root << c.growth;
    }
}

TEST(GrowthConvert, TheRootsCountAndTheRootsIndexAreInThePath) {
    v1::GrowthSpec none;
    EXPECT_EQ(resolveGrowth(none, kGrowthBox, "growth", {}).message(),
              "growth.roots: at least one root is needed");
    v1::GrowthSpec many = growthOf("");
    for (int k = 0; k < 100; ++k) *many.add_roots() = many.roots(0);
    EXPECT_EQ(resolveGrowth(many, kGrowthBox, "growth", {}).message(),
              "growth.roots = 101: at most 100 primary roots");
    v1::GrowthSpec two = growthOf("");
    *two.add_roots() = two.roots(0);
    two.mutable_roots(1)->set_diameter_m(-1.0);
    EXPECT_EQ(resolveGrowth(two, kGrowthBox, "pullout.growth.spec", {}).message(),
              "pullout.growth.spec.roots[1].diameter_m = -1 m: must be in (0, 0.0125] m");
}

TEST(GrowthConvert, BranchingFieldsAreCheckedOnlyWhenBranchingIsOn) {
    v1::GrowthSpec off = growthOf(R"("branching": {"insertion_angle_rad": 4})");
    EXPECT_TRUE(resolveGrowth(off, kGrowthBox, "growth", {}).isOk());
}

TEST(GrowthConvert, A3DBoxNeedsThreeCoordinates) {
    const std::vector<double> cube = {0.025, 0.025, 0.025};
    v1::GrowthSpec flat = growthOf(R"("seed_m": [0.01, 0.02])");
    EXPECT_EQ(resolveGrowth(flat, cube, "growth", {}).message(),
              "growth.roots[0].seed_m: needs 3 values (or none: a pore near the top)");
    v1::GrowthSpec down = growthOf("");
    ASSERT_TRUE(resolveGrowth(down, cube, "growth", {}).isOk());
    ASSERT_EQ(down.roots(0).direction_size(), 3);  // the default: down the last axis
    EXPECT_LT(down.roots(0).direction(2), 0.0);
}

TEST(GrowthConvert, UnsetFieldsTakeTheCoresDefaultsAndTheBoundsAreAccepted) {
    v1::GrowthSpec spec = growthOf("");
    ASSERT_TRUE(resolveGrowth(spec, kGrowthBox, "growth", {}).isOk());
    const GrowthSpec<2> d;
    const RootSpec<2> r;
    EXPECT_EQ(spec.max_time_step_s(), d.maxTimeStep);
    EXPECT_EQ(spec.max_steps(), d.maxSteps);
    EXPECT_FALSE(spec.has_surcharge_pa());  // unset: the specimen's lid stress
    const v1::RootSpec& root = spec.roots(0);
    EXPECT_EQ(root.seed_m_size(), 0);  // left to the run
    ASSERT_EQ(root.direction_size(), 2);
    EXPECT_EQ(root.direction(0), r.direction[0]);
    EXPECT_EQ(root.direction(1), r.direction[1]);
    EXPECT_EQ(root.segment_length_m(), 0.6 * 0.003);
    EXPECT_EQ(root.material().bond_modulus_pa(), r.material.bond.modulus);
    EXPECT_EQ(root.rule().candidates(), r.rule.candidates);
    EXPECT_EQ(root.rule().growing_zone_stiffness(), r.rule.growingZoneStiffness);
    EXPECT_EQ(root.rule().deflect_limit(), r.rule.deflectLimit);
    EXPECT_EQ(root.expansion().max_strain_per_step(), r.expansion.maxStrainPerStep);
    for (const char* json :
         {R"("diameter_m": 0.0125, "total_length_m": 0.005)", R"("segment_length_m": 0.006)",
          R"("taper_m_per_m": 0)", R"("rule": {"max_turn_rad": 1.5707963267948966})",
          R"("expansion": {"max_strain_per_step": 0.1, "initial_fraction": 1})",
          R"("seed_m": [0.0125, 0.02])"}) {
        v1::GrowthSpec ok = growthOf(json);
        const Status s = resolveGrowth(ok, kGrowthBox, "growth", {});
        EXPECT_TRUE(s.isOk()) << json << ": " << s.message();
    }
    v1::GrowthSpec zero = growthOf("", R"("surcharge_pa": 0, "checkpoint_every_steps": 0)");
    EXPECT_TRUE(resolveGrowth(zero, kGrowthBox, "growth", {}).isOk());
}

TEST(GrowthConvert, TheCantileverRulesFieldsAreRefusedByName) {
    // look_ahead and stall_limit meant nothing to the least-cost rule: their numbers are
    // reserved, and the JSON reader refuses a spec that still names them.
    for (const char* field : {"look_ahead", "stall_limit"}) {
        v1::RootSpec root;
        const Status s =
            fromJson(std::string(R"({"rule": {")") + field + R"(": 1}})", root, "growth.roots[0]");
        ASSERT_FALSE(s.isOk()) << field;
        EXPECT_EQ(s.code(), kBad);
        EXPECT_NE(s.message().find(field), std::string::npos) << s.message();
    }
}

}  // namespace
}  // namespace rhizo::server
