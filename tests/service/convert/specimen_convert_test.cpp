// The specimen converter alone (no server): defaults filled, every field's range with the
// error's full message (field path, value, unit, the allowed range), the server's limits, the
// validated core spec. The contact parameters' bounds are the contact laws' (checked there).
#include "server/convert/specimen_convert.hpp"

#include <gtest/gtest.h>

#include "tests/service/convert/convert_cases.hpp"

namespace rhizo::server {
namespace {

using testing::kBad;
using testing::parseJson;
using testing::RefusalCase;

Status resolve(const std::string& json, const std::string& path = "specimen",
               const Limits& limits = {}) {
    v1::SpecimenSpec spec = parseJson<v1::SpecimenSpec>(json);
    return resolveSpecimen(spec, path, limits);
}

// clang-format off
const RefusalCase kSpecimenCases[] = {
    {R"({"dimension": 4})", kBad, "specimen.dimension = 4: must be 2 or 3"},
    {R"({"dimension": -1})", kBad, "specimen.dimension = -1: must be 2 or 3"},
    {R"({"box_m": [0.02]})", kBad, "specimen.box_m: needs 2 values (one per axis), got 1"},
    {R"({"dimension": 3, "box_m": [0.02, 0.02]})", kBad, "specimen.box_m: needs 3 values (one per axis), got 2"},
    {R"({"box_m": [0.1, 0]})", kBad, "specimen.box_m[1] = 0 m: must be in (0, 10] m"},
    {R"({"box_m": [11, 0.1]})", kBad, "specimen.box_m[0] = 11 m: must be in (0, 10] m"},
    {R"({"min_diameter_m": 0.001, "max_diameter_m": 0.002, "box_m": [0.005, 0.02]})", kBad, "specimen.box_m[0] = 0.005 m: must be at least 5 x the largest diameter = 0.01 m"},
    {R"({"min_diameter_m": 0})", kBad, "specimen.min_diameter_m = 0 m: must be in (0, 0.1] m"},
    {R"({"min_diameter_m": 0.2})", kBad, "specimen.min_diameter_m = 0.2 m: must be in (0, 0.1] m"},
    {R"({"min_diameter_m": 0.003, "max_diameter_m": 0.002})", kBad, "specimen.max_diameter_m = 0.002 m: must be in [0.003, 0.1] m"},
    {R"({"max_diameter_m": 0.2})", kBad, "specimen.max_diameter_m = 0.2 m: must be in [0.0015, 0.1] m"},
    {R"({"fractions": [{"min_diameter_m": 0, "max_diameter_m": 0.002, "mass_fraction": 1}]})", kBad, "specimen.fractions[0].min_diameter_m = 0 m: must be in (0, 0.1] m"},
    {R"({"fractions": [{"min_diameter_m": 0.001, "max_diameter_m": 0.002, "mass_fraction": 1}, {"min_diameter_m": 0.002, "max_diameter_m": 0.001, "mass_fraction": 1}]})", kBad, "specimen.fractions[1].max_diameter_m = 0.001 m: must be in [0.002, 0.1] m"},
    {R"({"fractions": [{"min_diameter_m": 0.001, "max_diameter_m": 0.002, "mass_fraction": 0}]})", kBad, "specimen.fractions[0].mass_fraction = 0: must be in (0, 1e+06]"},
    {R"({"method": 7})", kBad, "specimen.method = 7: must be 1 (PREPARATION_METHOD_RADIUS_EXPANSION) or 2 (_LAYERED_DEPOSITION)"},
    {R"({"density_kg_per_m3": 0.5})", kBad, "specimen.density_kg_per_m3 = 0.5 kg/m³: must be in [1, 30000] kg/m³"},
    {R"({"density_kg_per_m3": 40000})", kBad, "specimen.density_kg_per_m3 = 40000 kg/m³: must be in [1, 30000] kg/m³"},
    {R"({"porosity": 0})", kBad, "specimen.porosity = 0: must be in (0, 1)"},
    {R"({"porosity": 1})", kBad, "specimen.porosity = 1: must be in (0, 1)"},
    {R"({"equilibrium_ratio": 0})", kBad, "specimen.equilibrium_ratio = 0: must be in (0, 1)"},
    {R"({"equilibrium_ratio": 1})", kBad, "specimen.equilibrium_ratio = 1: must be in (0, 1)"},
    {R"({"preparation_stress_pa": 0})", kBad, "specimen.preparation_stress_pa = 0 Pa: must be in (0, 1e+09] Pa"},
    {R"({"preparation_stress_pa": 2e9})", kBad, "specimen.preparation_stress_pa = 2e+09 Pa: must be in (0, 1e+09] Pa"},
    {R"({"local_damping": -0.1})", kBad, "specimen.local_damping = -0.1: must be in [0, 1)"},
    {R"({"local_damping": 1})", kBad, "specimen.local_damping = 1: must be in [0, 1)"},
    {R"({"gravity_m_per_s2": -1})", kBad, "specimen.gravity_m_per_s2 = -1 m/s²: must be in [0, 1000] m/s²"},
    {R"({"gravity_m_per_s2": 2000})", kBad, "specimen.gravity_m_per_s2 = 2000 m/s²: must be in [0, 1000] m/s²"},
    {R"({"confining_stress_pa": -1})", kBad, "specimen.confining_stress_pa = -1 Pa: must be in [0, 1e+09] Pa"},
    {R"({"confining_stress_pa": 2e9})", kBad, "specimen.confining_stress_pa = 2e+09 Pa: must be in [0, 1e+09] Pa"},
    {R"({"max_steps": 0})", kBad, "specimen.max_steps = 0: must be in [1, 1e+15]"},
    {R"({"max_steps": "2000000000000000"})", kBad, "specimen.max_steps = 2e+15: must be in [1, 1e+15]"},
    {R"({"time_step_fraction": 0})", kBad, "specimen.time_step_fraction = 0: must be in (0, 1]"},
    {R"({"time_step_fraction": 1.5})", kBad, "specimen.time_step_fraction = 1.5: must be in (0, 1]"},
    // The server's limits (the defaults of rhizod's flags).
    {R"({"max_steps": "1000000000000"})", StatusCode::kResourceExhausted, "specimen.max_steps = 1e+12: exceeds the server's limit of 50000000 steps (--max-steps)"},
};
// clang-format on

TEST(SpecimenConvert, EveryOutOfRangeFieldIsRefusedNamingItsPathValueAndRange) {
    for (const RefusalCase& c : kSpecimenCases) {
        const Status s = resolve(c.json);
        EXPECT_EQ(s.code(), c.code) << c.json << ": " << s.message();
        EXPECT_EQ(s.message(), c.message) << c.json;
    }
}

TEST(SpecimenConvert, TheBoundsThemselvesAreAcceptedWhereTheRangeIsClosed) {
    for (const char* json :
         {R"({"local_damping": 0})", R"({"time_step_fraction": 1})",
          R"({"confining_stress_pa": 0})", R"({"gravity_m_per_s2": 0})",
          R"({"density_kg_per_m3": 30000})", R"({"max_steps": 50000000})",
          R"({"min_diameter_m": 0.002, "max_diameter_m": 0.002})",
          R"({"min_diameter_m": 0.001, "max_diameter_m": 0.002, "box_m": [0.01, 0.02]})"}) {
        const Status s = resolve(json);
        EXPECT_TRUE(s.isOk()) << json << ": " << s.message();
    }
}

TEST(SpecimenConvert, ANonFiniteValueIsRefusedLikeAnOutOfRangeOne) {
    const Status s = resolve(R"({"porosity": "NaN"})");
    EXPECT_EQ(s.code(), kBad);
    EXPECT_EQ(s.message().rfind("specimen.porosity = ", 0), 0u) << s.message();
    EXPECT_NE(s.message().find(": must be in (0, 1)"), std::string::npos) << s.message();
}

TEST(SpecimenConvert, TheErrorsPathStartsWithTheCallersPath) {
    const Status s = resolve(R"({"porosity": 1.2})", "sweep.children[1].growth.specimen.spec");
    EXPECT_EQ(s.message(),
              "sweep.children[1].growth.specimen.spec.porosity = 1.2: must be in (0, 1)");
}

TEST(SpecimenConvert, TooManyParticlesForTheServerIsResourceExhausted) {
    Limits few;
    few.maxParticles = 100;
    const Status s = resolve(R"({"box_m": [0.05, 0.05]})", "specimen", few);
    EXPECT_EQ(s.code(), StatusCode::kResourceExhausted) << s.message();
    EXPECT_EQ(s.message().rfind("specimen.box_m: about ", 0), 0u) << s.message();
    EXPECT_NE(s.message().find("exceed the server's limit of 100 (--max-particles)"),
              std::string::npos)
        << s.message();
    EXPECT_TRUE(resolve(R"({"box_m": [0.015, 0.015]})", "specimen", few).isOk());  // ~57
}

TEST(SpecimenConvert, AnEmptySpecTakesTheCoresDefaultsAndSaysSo) {
    v1::SpecimenSpec spec;
    ASSERT_TRUE(resolveSpecimen(spec, "specimen", {}).isOk());
    const SpecimenSpec<2> d;
    EXPECT_EQ(spec.dimension(), 2);
    ASSERT_EQ(spec.box_m_size(), 2);
    EXPECT_EQ(spec.box_m(0), d.box[0]);
    EXPECT_EQ(spec.box_m(1), d.box[1]);
    EXPECT_EQ(spec.min_diameter_m(), d.sizes.minDiameter);
    EXPECT_EQ(spec.max_diameter_m(), d.sizes.maxDiameter);
    EXPECT_EQ(spec.density_kg_per_m3(), d.density);
    EXPECT_EQ(spec.porosity(), d.porosity);
    EXPECT_EQ(spec.method(), v1::PREPARATION_METHOD_RADIUS_EXPANSION);
    EXPECT_EQ(spec.local_damping(), d.localDamping);
    EXPECT_EQ(spec.seed(), d.seed);
    EXPECT_EQ(spec.max_steps(), d.maxSteps);
    EXPECT_EQ(spec.time_step_fraction(), d.timeStepFraction);
    EXPECT_TRUE(spec.soil().has_friction());
    EXPECT_TRUE(spec.wall().has_friction());
    // 3D has its own default porosity (0.40) and three box sides.
    v1::SpecimenSpec three;
    three.set_dimension(3);
    ASSERT_TRUE(resolveSpecimen(three, "specimen", {}).isOk());
    EXPECT_EQ(three.box_m_size(), 3);
    EXPECT_EQ(three.porosity(), 0.40);
}

TEST(SpecimenConvert, AResolvedSpecConvertsToTheValidatedCoreSpec) {
    v1::SpecimenSpec spec = parseJson<v1::SpecimenSpec>(
        R"({"box_m": [0.02, 0.03], "porosity": 0.25, "seed": 7, "density_kg_per_m3": 2650,
                  "method": "PREPARATION_METHOD_LAYERED_DEPOSITION", "confining_stress_pa": 5e3,
                  "fractions": [{"min_diameter_m": 0.001, "max_diameter_m": 0.0015,
                                 "mass_fraction": 2}]})");
    ASSERT_TRUE(resolveSpecimen(spec, "specimen", {}).isOk());
    auto core = specimenToCore<2>(spec, "specimen", {}, 3);
    ASSERT_TRUE(core) << core.status().message();
    EXPECT_EQ(core->box[0], 0.02);
    EXPECT_EQ(core->box[1], 0.03);
    EXPECT_EQ(core->porosity, 0.25);
    EXPECT_EQ(core->seed, 7u);
    EXPECT_EQ(core->density, 2650.0);
    EXPECT_EQ(core->method, PreparationMethod::kLayeredDeposition);
    EXPECT_EQ(core->confiningStress, 5e3);
    ASSERT_EQ(core->sizes.fractions.size(), 1u);
    EXPECT_EQ(core->sizes.fractions[0].maxDiameter, 0.0015);
    EXPECT_EQ(core->sizes.fractions[0].massFraction, 2.0);
    EXPECT_EQ(core->threads, 3);
    EXPECT_TRUE(validateSpecimenSpec(*core).isOk());
}

TEST(SpecimenConvert, TheCoreSpecOfAnotherDimensionOrOfABadSpecIsRefused) {
    v1::SpecimenSpec spec;
    spec.set_dimension(3);
    ASSERT_TRUE(resolveSpecimen(spec, "specimen", {}).isOk());
    auto two = specimenToCore<2>(spec, "specimen", {}, 1);
    ASSERT_FALSE(two);
    EXPECT_EQ(two.status().message(), "specimen.dimension = 3: must be 2 here");
    EXPECT_TRUE(specimenToCore<3>(spec, "specimen", {}, 1));
    spec.set_porosity(1.5);  // a resolved spec changed afterwards is checked again
    auto bad = specimenToCore<3>(spec, "specimen", {}, 1);
    ASSERT_FALSE(bad);
    EXPECT_EQ(bad.status().message(), "specimen.porosity = 1.5: must be in (0, 1)");
}

}  // namespace
}  // namespace rhizo::server
