// The sweep expander alone (no server): the cartesian product of the axes in order (first axis
// slowest), each child a copy of the base with the axis values set, and the errors naming the
// axis.
#include "server/convert/sweep_expand.hpp"

#include <gtest/gtest.h>

#include "tests/service/convert/convert_cases.hpp"

namespace rhizo::server {
namespace {

using testing::parseJson;

TEST(SweepExpand, ChildrenAreTheProductOfTheAxesFirstAxisSlowest) {
    const auto sweep =
        parseJson<v1::SweepSpec>(R"({"base": {"growth": {"specimen": {"spec": {"porosity": 0.2}},
        "roots": [{"diameter_m": 0.003}]}}, "axes": [
        {"field": "growth.specimen.spec.porosity", "values": [0.21, 0.22]},
        {"field": "growth.roots[0].diameter_m", "values": [0.001, 0.002, 0.004]}]})");
    auto children = expandSweep(sweep, "sweep", {});
    ASSERT_TRUE(children) << children.status().message();
    ASSERT_EQ(children->size(), 6u);
    for (std::size_t k = 0; k < 6; ++k) {
        const v1::GrowthSpec& g = (*children)[k].growth();
        EXPECT_EQ(g.specimen().spec().porosity(), k < 3 ? 0.21 : 0.22) << k;
        EXPECT_EQ(g.roots(0).diameter_m(), (std::vector{0.001, 0.002, 0.004})[k % 3]) << k;
    }
}

TEST(SweepExpand, AnAxisIntoAMessageTheBaseLeftUnsetCreatesIt) {
    const auto sweep = parseJson<v1::SweepSpec>(
        R"({"base": {"growth": {"roots": [{"diameter_m": 0.003}]}}, "axes": [
        {"field": "growth.roots[0].material.bond_modulus_pa", "values": [1e7, 3e8]}]})");
    auto children = expandSweep(sweep, "sweep", {});
    ASSERT_TRUE(children) << children.status().message();
    ASSERT_EQ(children->size(), 2u);
    EXPECT_EQ((*children)[0].growth().roots(0).material().bond_modulus_pa(), 1e7);
    EXPECT_EQ((*children)[1].growth().roots(0).material().bond_modulus_pa(), 3e8);
    EXPECT_EQ((*children)[1].growth().roots(0).diameter_m(), 0.003);
}

TEST(SweepExpand, LinkedFieldsMoveWithTheirAxis) {
    const auto sweep =
        parseJson<v1::SweepSpec>(R"({"base": {"specimen": {"min_diameter_m": 0.0015}}, "axes": [
        {"field": "specimen.min_diameter_m", "values": [0.001, 0.002],
         "linked": [{"field": "specimen.max_diameter_m", "values": [0.0015, 0.003]}]},
        {"field": "specimen.seed", "values": [1, 2, 3]}]})");
    auto children = expandSweep(sweep, "sweep", {});
    ASSERT_TRUE(children) << children.status().message();
    ASSERT_EQ(children->size(), 6u);
    for (std::size_t k = 0; k < 6; ++k) {
        const v1::SpecimenSpec& s = (*children)[k].specimen();
        EXPECT_EQ(s.min_diameter_m(), k < 3 ? 0.001 : 0.002) << k;
        EXPECT_EQ(s.max_diameter_m(), k < 3 ? 0.0015 : 0.003) << k;
        EXPECT_EQ(s.seed(), k % 3 + 1) << k;
    }
    auto uneven = expandSweep(parseJson<v1::SweepSpec>(R"({"base": {"specimen": {}}, "axes": [
        {"field": "specimen.min_diameter_m", "values": [0.001, 0.002],
         "linked": [{"field": "specimen.max_diameter_m", "values": [0.0015]}]}]})"),
                              "sweep", {});
    ASSERT_FALSE(uneven);
    EXPECT_EQ(uneven.status().message(),
              "sweep.axes[0].linked[0].values: needs as many values as the axis (2), has 1");
    auto missing = expandSweep(
        parseJson<v1::SweepSpec>(R"({"base": {"specimen": {"box_m": [0.1, 0.1]}}, "axes": [
        {"field": "specimen.seed", "values": [1],
         "linked": [{"field": "specimen.box_m[5]", "values": [1]}]}]})"),
        "sweep", {});
    ASSERT_FALSE(missing);
    EXPECT_EQ(missing.status().message(),
              "sweep.axes[0].linked[0].field: 'specimen.box_m[5]' is not a path into the base "
              "spec");
}

TEST(SweepExpand, BadSweepsAreRefusedNamingTheAxis) {
    struct Case {
        const char* json;
        StatusCode code;
        const char* message;
    };
    // clang-format off
    const Case cases[] = {
        {R"({"axes": [{"field": "specimen.porosity", "values": [0.2]}]})", StatusCode::kInvalidArgument, "sweep.base: needs a specimen, growth, pullout or shear spec"},
        {R"({"base": {"sweep": {}}, "axes": [{"field": "x", "values": [1]}]})", StatusCode::kInvalidArgument, "sweep.base: cannot itself be a sweep"},
        {R"({"base": {"specimen": {}}})", StatusCode::kInvalidArgument, "sweep.axes: at least one axis is needed"},
        {R"({"base": {"specimen": {}}, "axes": [{"values": [1]}]})", StatusCode::kInvalidArgument, "sweep.axes[0].field: must name a spec field"},
        {R"({"base": {"specimen": {}}, "axes": [{"field": "specimen.porosity"}, {"field": "specimen.seed", "values": []}]})", StatusCode::kInvalidArgument, "sweep.axes[0].values: at least one value is needed"},
        {R"({"base": {"specimen": {"box_m": [0.1, 0.1]}}, "axes": [{"field": "specimen.box_m[2]", "values": [1]}]})", StatusCode::kInvalidArgument, "sweep.axes[0].field: 'specimen.box_m[2]' is not a path into the base spec"},
    };
    // clang-format on
    for (const Case& c : cases) {
        auto children = expandSweep(parseJson<v1::SweepSpec>(c.json), "sweep", {});
        ASSERT_FALSE(children) << c.json;
        EXPECT_EQ(children.status().code(), c.code) << c.json;
        EXPECT_EQ(children.status().message(), c.message) << c.json;
    }
    // A field the spec does not have is refused by the strict JSON reading, naming the axes.
    auto unknown = expandSweep(
        parseJson<v1::SweepSpec>(
            R"({"base": {"specimen": {}}, "axes": [{"field": "specimen.nope", "values": [1]}]})"),
        "sweep", {});
    ASSERT_FALSE(unknown);
    EXPECT_EQ(unknown.status().code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(unknown.status().message().rfind("sweep.axes", 0), 0u) << unknown.status().message();
    EXPECT_NE(unknown.status().message().find("nope"), std::string::npos);
}

TEST(SweepExpand, MoreChildrenThanAllowedIsResourceExhausted) {
    v1::SweepSpec sweep;
    sweep.mutable_base()->mutable_specimen();
    for (int a = 0; a < 2; ++a) {
        auto* axis = sweep.add_axes();
        axis->set_field(a == 0 ? "specimen.porosity" : "specimen.density_kg_per_m3");
        for (int k = 0; k < 40; ++k) axis->add_values(1.0 + k);
    }
    auto many = expandSweep(sweep, "sweep", {});  // 1600 > kMaxSweepChildren
    ASSERT_FALSE(many);
    EXPECT_EQ(many.status().code(), StatusCode::kResourceExhausted);
    EXPECT_EQ(many.status().message(),
              "sweep.axes = 1600 children: at most 1000 children per sweep");
    Limits small;
    small.maxQueuedJobs = 10;  // the queue bounds it too
    sweep.mutable_axes(1)->clear_values();
    sweep.mutable_axes(1)->add_values(1000.0);
    auto queued = expandSweep(sweep, "sweep", small);
    ASSERT_FALSE(queued);
    EXPECT_EQ(queued.status().message(), "sweep.axes = 40 children: at most 10 children per sweep");
}

}  // namespace
}  // namespace rhizo::server
