/// What every law provides beside its kernel (core/contact/contact_law.hpp), against closed forms:
/// the elastic energy of a resting contact as World::energy and normalEnergyOfParticle sum it,
/// and the one set of ContactParams bounds (core/contact/contact_validation.hpp) with the names a
/// caller gives its fields.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <type_traits>

#include "core/contact/contact_validation.hpp"
#include "core/observe/energy.hpp"
#include "tests/core/scene_helpers.hpp"

namespace rhizo {
namespace {

constexpr double kRadius = 1e-3;   // R [m]
constexpr double kDensity = 2650;  // [kg/m³]
constexpr double kOverlap = 2e-5;  // δ [m]

/// Two touching spheres at rest with overlap kOverlap under `model`.
Result<World<3>> restingPair(ContactModel model, const ContactParams& c) {
    WorldSpec<3> spec = test::twoBallsOnX<3>(kRadius, kDensity, c, 1e-9, -kOverlap);
    spec.settings.contactModel = model;
    return World<3>::create(spec);
}

TEST(ContactLawEnergy, HertzNormalEnergyIsEightFifteenthsEStarRootRDeltaToTheFiveHalves3D) {
    ContactParams c;
    c.effectiveModulus = 50e6;
    c.stiffnessRatio = 1.2;
    auto world = restingPair(ContactModel::kHertzMindlin, c);
    ASSERT_TRUE(world) << world.status().toString();
    const double rbar = 0.5 * kRadius;
    const double expected =
        8.0 / 15.0 * c.effectiveModulus * std::sqrt(rbar) * std::pow(kOverlap, 2.5);
    // At rest no shear or rolling spring is loaded: the contact energy is the normal one.
    EXPECT_NEAR(world->energy().contactElastic, expected, 1e-12 * expected);
    EXPECT_NEAR(normalEnergyOfParticle(world->state(), 0), expected, 1e-12 * expected);
}

TEST(ContactLawEnergy, LinearNormalEnergyIsHalfKDeltaSquared3D) {
    const ContactParams c = test::springContact(1e5, 4e4, 0.5);
    auto world = restingPair(ContactModel::kLinear, c);
    ASSERT_TRUE(world) << world.status().toString();
    const double expected = 0.5 * 1e5 * kOverlap * kOverlap;
    EXPECT_NEAR(world->energy().contactElastic, expected, 1e-12 * expected);
    EXPECT_NEAR(normalEnergyOfParticle(world->state(), 1), expected, 1e-12 * expected);
}

TEST(ContactParamsBounds, DampingRatioIsInZeroOneClosed) {
    ContactParams c = test::springContact(1e5, 4e4, 0.5);
    for (double beta : {0.0, 0.5, 1.0}) {
        c.normalDampingRatio = beta;
        c.shearDampingRatio = beta;
        EXPECT_TRUE(validateContactParams(c, "soil")) << beta;
    }
    c.shearDampingRatio = 0.0;
    c.normalDampingRatio = 1.01;
    const Status s = validateContactParams(c, "soil");
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(s.message(), "soil.normalDampingRatio = 1.01: must be in [0, 1]");
    c.normalDampingRatio = -0.1;
    EXPECT_FALSE(validateContactParams(c, "soil"));
}

TEST(ContactParamsBounds, CallersNameTheFieldsAndSkipTheOnesTheyDoNotHave) {
    ContactFieldNames names;
    names.friction = "friction_coefficient";
    names.normalStiffness = nullptr;
    ContactParams c;  // no stiffness at all
    c.friction = -1.0;
    EXPECT_EQ(validateContactParams(c, "spec.soil", names).message(),
              "spec.soil.effectiveModulus = 0 Pa: must be finite and > 0");
    c.effectiveModulus = 1e6;
    EXPECT_EQ(validateContactParams(c, "spec.soil", names).message(),
              "spec.soil.friction_coefficient = -1: must be finite and >= 0");
    c.friction = 0.5;
    c.normalStiffness = -1.0;  // not the caller's field: not checked
    EXPECT_TRUE(validateContactParams(c, "spec.soil", names));
    EXPECT_EQ(validateContactParams(c, "spec.soil").message(),
              "spec.soil.normalStiffness = -1 N/m: must be finite and >= 0");
}

TEST(ContactModelChoice, UnknownModelsAndHertzIn2DAreRefused) {
    EXPECT_TRUE(validateContactModel<2>(ContactModel::kLinear, "m"));
    EXPECT_TRUE(validateContactModel<2>(ContactModel::kRollingResistance, "m"));
    EXPECT_TRUE(validateContactModel<3>(ContactModel::kHertzMindlin, "m"));
    const Status in2D = validateContactModel<2>(ContactModel::kHertzMindlin, "m");
    EXPECT_NE(in2D.message().find("m: kHertzMindlin is not defined for plane disks"),
              std::string::npos)
        << in2D.message();
    const Status unknown = validateContactModel<3>(static_cast<ContactModel>(9), "m");
    EXPECT_EQ(unknown.message(),
              "m = 9: must be kLinear (0), kRollingResistance (1) or kHertzMindlin (2)");
}

TEST(ContactModelChoice, WithLawDispatchesEveryModelToItsLaw) {
    auto name = [](ContactModel m) {
        return withLaw<3>(m, []<class Law>(std::type_identity<Law>) {
            if constexpr (std::is_same_v<Law, LinearLaw<3>>) return 0;
            if constexpr (std::is_same_v<Law, RollingResistanceLaw<3>>) return 1;
            if constexpr (std::is_same_v<Law, HertzMindlinLaw<3>>) return 2;
            return -1;
        });
    };
    for (std::size_t k = 0; k < kContactModelNames.size(); ++k) {
        EXPECT_EQ(name(static_cast<ContactModel>(k)), static_cast<int>(k));
    }
}

TEST(ContactParamsBounds, TheTableIsWhatValidationChecks) {
    const ContactParams valid = test::springContact(1e5, 4e4, 0.5);
    ASSERT_TRUE(validateContactParams(valid, "soil"));
    const auto bounds = contactFieldBounds();
    EXPECT_EQ(bounds.size(), 10u);  // every field of ContactParams
    for (const ContactFieldBound& b : bounds) {
        const std::string named = std::string("soil.") + b.field + " = ";
        // Just beyond each end (an open one: at it) the value is refused, naming the field.
        ContactParams c = valid;
        c.*b.member = b.minOpen ? b.min : b.min - 0.1;
        EXPECT_EQ(validateContactParams(c, "soil").message().rfind(named, 0), 0u) << b.field;
        if (std::isfinite(b.max)) {
            c = valid;
            c.*b.member = b.maxOpen ? b.max : b.max + 0.1;
            EXPECT_EQ(validateContactParams(c, "soil").message().rfind(named, 0), 0u) << b.field;
        }
        // Within it (at a closed end) it is accepted.
        c = valid;
        c.*b.member = std::isfinite(b.max) ? b.max : b.min + 1.0;
        EXPECT_TRUE(validateContactParams(c, "soil")) << b.field;
    }
    // E* alone carries the stiffness for a caller without k_n (the server's proto): > 0 then,
    // ≥ 0 with k_n or for an inert pair.
    ContactFieldNames noSprings;
    noSprings.normalStiffness = nullptr;
    EXPECT_TRUE(contactFieldBounds(noSprings).front().minOpen);
    EXPECT_FALSE(contactFieldBounds(noSprings, /*inert=*/true).front().minOpen);
    EXPECT_FALSE(bounds.front().minOpen);
    EXPECT_EQ(contactFieldBounds(noSprings).size(), 9u);  // k_n not named: not listed
}

}  // namespace
}  // namespace rhizo
