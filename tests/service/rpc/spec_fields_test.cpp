// The dry run's field table: every leaf of a resolved spec by its sweep path, with the range the
// converter checked it against (recorded, not copied: the same text a refusal states) and its
// unit from the check or from the field name's SI suffix.
#include "server/rpc/spec_fields.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "server/convert/specimen_convert.hpp"

namespace rhizo::server {
namespace {

TEST(SpecFields, EveryLeafHasItsPathValueAndTheRangeTheConverterChecked) {
    v1::JobSpec spec;
    RangeRecorder recorder;
    ASSERT_TRUE(resolveSpecimen(*spec.mutable_specimen(), "specimen", Limits{}));
    const auto fields = specFields(spec, recorder.ranges);
    std::map<std::string, v1::SpecField> byPath;
    for (const auto& f : fields) byPath[f.path()] = f;
    ASSERT_TRUE(byPath.count("specimen.porosity"));
    const v1::SpecField& porosity = byPath["specimen.porosity"];
    EXPECT_EQ(porosity.value_json(), "0.2");
    EXPECT_TRUE(porosity.has_range());
    EXPECT_TRUE(porosity.min_open() && porosity.max_open());
    EXPECT_EQ(porosity.range(), "(0, 1)");
    // The refusal of a value outside states the same range.
    v1::JobSpec bad = spec;
    bad.mutable_specimen()->set_porosity(1.5);
    const Status refused = resolveSpecimen(*bad.mutable_specimen(), "specimen", Limits{});
    EXPECT_NE(refused.message().find("must be in " + porosity.range()), std::string::npos)
        << refused.message();
    ASSERT_TRUE(byPath.count("specimen.box_m[1]"));
    EXPECT_EQ(byPath["specimen.box_m[1]"].unit(), "m");
    EXPECT_EQ(byPath["specimen.density_kg_per_m3"].unit(), "kg/m³");
    // Checked by the core's own validation: the range is the core's table (contactFieldBounds),
    // up to +∞; E* must be > 0, since the proto has no explicit spring to carry the stiffness.
    ASSERT_TRUE(byPath.count("specimen.soil.effective_modulus_pa"));
    const v1::SpecField& modulus = byPath["specimen.soil.effective_modulus_pa"];
    EXPECT_EQ(modulus.unit(), "Pa");
    EXPECT_TRUE(modulus.has_range());
    EXPECT_TRUE(modulus.min_open());
    EXPECT_EQ(modulus.min(), 0.0);
    EXPECT_TRUE(std::isinf(modulus.max()));
    EXPECT_EQ(modulus.range(), "(0, ∞) Pa");
    EXPECT_EQ(byPath["specimen.wall.normal_damping_ratio"].range(), "[0, 1]");
    bad = spec;
    bad.mutable_specimen()->mutable_wall()->set_normal_damping_ratio(1.2);
    EXPECT_NE(resolveSpecimen(*bad.mutable_specimen(), "specimen", Limits{})
                  .message()
                  .find("specimen.wall.normal_damping_ratio = 1.2: must be in [0, 1]"),
              std::string::npos);
    // An enum lists its values, from the proto's descriptor.
    const v1::SpecField& method = byPath["specimen.method"];
    ASSERT_EQ(method.choices_size(), v1::PreparationMethod_descriptor()->value_count());
    EXPECT_EQ(method.choices(1), "PREPARATION_METHOD_RADIUS_EXPANSION");
    EXPECT_EQ(byPath["specimen.soil.model"].choices_size(),
              v1::ContactParams::Model_descriptor()->value_count());
    EXPECT_EQ(byPath["specimen.porosity"].choices_size(), 0);
}

TEST(SpecFields, ARequestsFieldsAreItsOwnLeavesWithTheRangesCheckedAtTheirPaths) {
    v1::JobSpec request;
    request.mutable_sweep()->mutable_base()->mutable_specimen()->set_porosity(0.3);
    RangeRecorder recorder;
    v1::SpecimenSpec child = request.sweep().base().specimen();
    ASSERT_TRUE(resolveSpecimen(child, "sweep.children[0].specimen", Limits{}));
    std::map<std::string, v1::SpecField> byPath;
    for (const auto& f : requestFields(request, recorder.ranges)) byPath[f.path()] = f;
    // Only what the request holds (no default filled in), with its first child's range.
    ASSERT_TRUE(byPath.count("sweep.base.specimen.porosity"));
    EXPECT_EQ(byPath["sweep.base.specimen.porosity"].value_json(), "0.3");
    EXPECT_EQ(byPath["sweep.base.specimen.porosity"].range(), "(0, 1)");
    EXPECT_EQ(byPath.count("sweep.base.specimen.min_diameter_m"), 0u);
}

TEST(SpecFields, NothingIsRecordedWithoutARecorderAndRecordersNest) {
    v1::JobSpec spec;
    ASSERT_TRUE(resolveSpecimen(*spec.mutable_specimen(), "specimen", Limits{}));  // no recorder
    RangeRecorder outer;
    {
        RangeRecorder inner;
        ASSERT_TRUE(resolveSpecimen(*spec.mutable_specimen(), "specimen", Limits{}));
        EXPECT_FALSE(inner.ranges.empty());
    }
    EXPECT_TRUE(outer.ranges.empty());
}

TEST(SpecFields, UnitsComeFromTheLongestSuffix) {
    EXPECT_EQ(unitOfName("pull_velocity_m_per_s"), "m/s");
    EXPECT_EQ(unitOfName("gravity_m_per_s2"), "m/s²");
    EXPECT_EQ(unitOfName("gravitropism_rad_per_m"), "rad/m");
    EXPECT_EQ(unitOfName("max_time_step_s"), "s");
    EXPECT_EQ(unitOfName("insertion_angle_rad"), "rad");
    EXPECT_EQ(unitOfName("porosity"), "");
    EXPECT_EQ(unitOfName("_m"), "");
}

}  // namespace
}  // namespace rhizo::server
