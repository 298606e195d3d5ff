// The trials' converters alone (no server): the pullout's and the direct shear's own fields —
// defaults filled, every field's range with the error's full message, the server's limits. The
// shear's split height and displacement are checked against the box of the specimen it
// descends from.
#include "server/convert/trial_convert.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/scenes/pullout/pullout.hpp"
#include "core/scenes/shear/direct_shear.hpp"
#include "tests/service/convert/convert_cases.hpp"

namespace rhizo::server {
namespace {

using testing::kBad;
using testing::parseJson;
using testing::RefusalCase;

// clang-format off
const RefusalCase kPulloutCases[] = {
    {R"({"root": 1})", kBad, "pullout.root = 1: must be in [0, 0]"},
    {R"({"root": -1})", kBad, "pullout.root = -1: must be in [0, 0]"},
    {R"({"clamp_nodes": 0})", kBad, "pullout.clamp_nodes = 0: must be in [1, 1000]"},
    {R"({"clamp_nodes": 1001})", kBad, "pullout.clamp_nodes = 1001: must be in [1, 1000]"},
    {R"({"pull_velocity_m_per_s": 0})", kBad, "pullout.pull_velocity_m_per_s = 0 m/s: must be in (0, 10] m/s"},
    {R"({"pull_velocity_m_per_s": 11})", kBad, "pullout.pull_velocity_m_per_s = 11 m/s: must be in (0, 10] m/s"},
    {R"({"max_displacement_m": 0})", kBad, "pullout.max_displacement_m = 0 m: must be in (0, 10] m"},
    {R"({"max_displacement_m": 20})", kBad, "pullout.max_displacement_m = 20 m: must be in (0, 10] m"},
    {R"({"stop_force_fraction": -0.5})", kBad, "pullout.stop_force_fraction = -0.5: must be in [0, 1)"},
    {R"({"stop_force_fraction": 1})", kBad, "pullout.stop_force_fraction = 1: must be in [0, 1)"},
    {R"({"max_steps": 0})", kBad, "pullout.max_steps = 0: must be in [1, 1e+15]"},
    {R"({"pull_direction": [0, 0]})", kBad, "pullout.pull_direction: must be finite and non-zero (or empty: along the top segment)"},
    {R"({"lid": {"mode": "MODE_FREE_SURFACE", "max_speed_m_per_s": 0}})", kBad, "pullout.lid.max_speed_m_per_s = 0 m/s: must be in (0, 10] m/s"},
    {R"({"lid": {"mode": "MODE_UNSPECIFIED"}})", kBad, "pullout.lid.mode: must be MODE_RIGID, MODE_SERVO or MODE_FREE_SURFACE (got 0)"},
    {R"({"max_steps": "60000000"})", StatusCode::kResourceExhausted, "pullout.max_steps = 6e+07: exceeds the server's limit of 50000000 steps (--max-steps)"},
};

const std::vector<double> kShearBox = {0.02, 0.03};  // the specimen's box [m]

const RefusalCase kShearCases[] = {
    {R"({"split_height_m": 0})", kBad, "shear.split_height_m = 0 m: must be in (0, 0.03) m"},
    {R"({"split_height_m": 0.03})", kBad, "shear.split_height_m = 0.03 m: must be in (0, 0.03) m"},
    {R"({"normal_stress_pa": -5})", kBad, "shear.normal_stress_pa = -5 Pa: must be in [0, 1e+09] Pa"},
    {R"({"normal_stress_pa": 2e9})", kBad, "shear.normal_stress_pa = 2e+09 Pa: must be in [0, 1e+09] Pa"},
    {R"({"shear_velocity_m_per_s": 0})", kBad, "shear.shear_velocity_m_per_s = 0 m/s: must be in (0, 10] m/s"},
    {R"({"shear_velocity_m_per_s": 12})", kBad, "shear.shear_velocity_m_per_s = 12 m/s: must be in (0, 10] m/s"},
    {R"({"max_displacement_m": 0})", kBad, "shear.max_displacement_m = 0 m: must be in (0, 0.01] m"},
    {R"({"max_displacement_m": 0.011})", kBad, "shear.max_displacement_m = 0.011 m: must be in (0, 0.01] m"},
    {R"({"max_steps": 0})", kBad, "shear.max_steps = 0: must be in [1, 1e+15]"},
    {R"({"max_steps": "60000000"})", StatusCode::kResourceExhausted, "shear.max_steps = 6e+07: exceeds the server's limit of 50000000 steps (--max-steps)"},
};
// clang-format on

TEST(TrialConvert, EveryOutOfRangePulloutFieldIsRefusedNamingItsPathValueAndRange) {
    for (const RefusalCase& c : kPulloutCases) {
        auto spec = parseJson<v1::PulloutSpec>(c.json);
        const Status s = resolvePullout(spec, 1, "pullout", {});
        EXPECT_EQ(s.code(), c.code) << c.json << ": " << s.message();
        EXPECT_EQ(s.message(), c.message) << c.json;
    }
}

TEST(TrialConvert, APulloutTakesTheCoresDefaultsAndItsBoundsAreAccepted) {
    v1::PulloutSpec spec;
    ASSERT_TRUE(resolvePullout(spec, 2, "pullout", {}).isOk());
    const PulloutSpec<2> d;
    EXPECT_EQ(spec.root(), 0);
    EXPECT_EQ(spec.clamp_nodes(), d.clamp.nodes);
    EXPECT_EQ(spec.pull_velocity_m_per_s(), d.velocity);
    EXPECT_EQ(spec.max_displacement_m(), d.maxDisplacement);
    EXPECT_EQ(spec.stop_force_fraction(), d.stopForceFraction);
    EXPECT_EQ(spec.max_steps(), d.maxSteps);
    for (const char* json :
         {R"({"root": 1})", R"({"clamp_nodes": 1000})", R"({"stop_force_fraction": 0})",
          R"({"pull_velocity_m_per_s": 10})", R"({"pull_direction": [1, 1]})"}) {
        auto ok = parseJson<v1::PulloutSpec>(json);
        const Status s = resolvePullout(ok, 2, "pullout", {});
        EXPECT_TRUE(s.isOk()) << json << ": " << s.message();
    }
    // No lid: the walls as the growth left them, nothing filled in (the stored spec, and so its
    // hash, as before the field existed).
    EXPECT_FALSE(spec.has_lid());
    // A pull's lid follows the soil the root drags up: its speed cap is twice the pull velocity,
    // never below the growth's 0.1 m/s (stage_boundary.hpp, pullLidSpeed).
    for (const double v : {0.005, 0.2}) {
        auto lid = parseJson<v1::PulloutSpec>(R"({"lid": {"mode": "MODE_FREE_SURFACE"}})");
        lid.set_pull_velocity_m_per_s(v);
        ASSERT_TRUE(resolvePullout(lid, 1, "pullout", {}).isOk()) << v;
        EXPECT_EQ(lid.lid().max_speed_m_per_s(), std::max(0.1, 2.0 * v)) << v;
        EXPECT_TRUE(lid.lid().has_stress_pa());
        EXPECT_EQ(lid.lid().stress_pa(), 0.0);
    }
    auto named = parseJson<v1::PulloutSpec>(R"({"clamp_nodes": 0})");
    EXPECT_EQ(resolvePullout(named, 1, "sweep.children[3].pullout", {}).message(),
              "sweep.children[3].pullout.clamp_nodes = 0: must be in [1, 1000]");
}

TEST(TrialConvert, EveryOutOfRangeShearFieldIsRefusedNamingItsPathValueAndRange) {
    for (const RefusalCase& c : kShearCases) {
        auto spec = parseJson<v1::ShearSpec>(c.json);
        const Status s = resolveShear(spec, kShearBox, "shear", {});
        EXPECT_EQ(s.code(), c.code) << c.json << ": " << s.message();
        EXPECT_EQ(s.message(), c.message) << c.json;
    }
}

TEST(TrialConvert, AShearTakesTheCoresDefaultsAndSplitsAtHalfItsSpecimensHeight) {
    v1::ShearSpec spec;
    ASSERT_TRUE(resolveShear(spec, kShearBox, "shear", {}).isOk());
    const DirectShearSpec<2> d;
    EXPECT_EQ(spec.split_height_m(), 0.015);
    EXPECT_EQ(spec.normal_stress_pa(), d.normalStress);
    EXPECT_EQ(spec.shear_velocity_m_per_s(), d.shearVelocity);
    EXPECT_EQ(spec.max_displacement_m(), d.maxDisplacement);
    EXPECT_EQ(spec.max_steps(), d.maxSteps);
    v1::ShearSpec cube;  // 3D: the height is the last axis
    ASSERT_TRUE(resolveShear(cube, {0.04, 0.04, 0.05}, "shear", {}).isOk());
    EXPECT_EQ(cube.split_height_m(), 0.025);
    for (const char* json : {R"({"normal_stress_pa": 0})", R"({"max_displacement_m": 0.01})",
                             R"({"split_height_m": 0.029})"}) {
        auto ok = parseJson<v1::ShearSpec>(json);
        const Status s = resolveShear(ok, kShearBox, "shear", {});
        EXPECT_TRUE(s.isOk()) << json << ": " << s.message();
    }
}

}  // namespace
}  // namespace rhizo::server
