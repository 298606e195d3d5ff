/// Bad input never crashes (DESIGN §1.5, §5): each out-of-range field is refused by
/// World<D>::create or by the mutator with kInvalidArgument and a message naming the field and
/// its value; a time step above the stable limit is refused with kUnstable naming the limit.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/base/format.hpp"
#include "core/world/world.hpp"

namespace rhizo {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// A valid scene: three grains of radius 1 mm in a 10 mm box (walls from boxWalls), two of them
/// touching and bonded, under gravity, at a time step well below the stable limit.
template <int D>
WorldSpec<D> validSpec() {
    WorldSpec<D> spec;
    spec.settings.timeStep = 1e-6;
    spec.settings.gravity = -9.81 * Vec<D>::Unit(D - 1);
    spec.materials.density = {2650.0};
    ContactParams c;
    c.normalStiffness = 1e5;
    c.shearStiffness = 4e4;
    c.rollingFriction = 0.1;
    spec.materials.contact = {c};
    spec.materials.bond = {BondParams{}};
    spec.walls = boxWalls<D>(Vec<D>::Zero(), Vec<D>::Constant(0.01), 0);
    for (double x : {0.003, 0.00499, 0.008}) {
        ParticleSpec<D> p;
        p.position = Vec<D>::Constant(0.005);
        p.position.x() = x;
        p.radius = 1e-3;
        spec.particles.push_back(p);
    }
    spec.bonds = {BondSpec{0, 1, 0}};
    return spec;
}

template <int D>
struct BadCase {
    const char* what;
    std::function<void(WorldSpec<D>&)> spoil;
    std::vector<std::string> fragments;  ///< each must appear in the message
};

void expectMessage(const Status& status, StatusCode code,
                   const std::vector<std::string>& fragments) {
    EXPECT_EQ(status.code(), code) << status.toString();
    for (const std::string& f : fragments) {
        EXPECT_NE(status.message().find(f), std::string::npos)
            << "'" << f << "' missing from: " << status.toString();
    }
}

template <int D>
void expectEachRefused(const std::vector<BadCase<D>>& cases) {
    ASSERT_TRUE(World<D>::create(validSpec<D>())) << "the unspoilt scene must be valid";
    for (const BadCase<D>& c : cases) {
        SCOPED_TRACE(c.what);
        WorldSpec<D> spec = validSpec<D>();
        c.spoil(spec);
        auto world = World<D>::create(spec);
        ASSERT_FALSE(world);
        expectMessage(world.status(), StatusCode::kInvalidArgument, c.fragments);
    }
}

template <int D>
std::vector<BadCase<D>> particleCases() {
    using S = WorldSpec<D>;
    return {
        {"negative radius",
         [](S& s) { s.particles[1].radius = -1e-3; },
         {"particles[1].radius = " + fmt(-1e-3) + " m", "> 0"}},
        {"zero radius",
         [](S& s) { s.particles[1].radius = 0.0; },
         {"particles[1].radius = 0 m", "> 0"}},
        {"NaN radius",
         [](S& s) { s.particles[2].radius = kNaN; },
         {"particles[2].radius = nan m", "finite"}},
        {"NaN position",
         [](S& s) { s.particles[1].position.x() = kNaN; },
         {"particles[1].position = (nan, ", "must be finite"}},
        {"infinite position",
         [](S& s) { s.particles[0].position[D - 1] = kInf; },
         {"particles[0].position = (0.003, ", "inf)", "must be finite"}},
        {"NaN velocity",
         [](S& s) { s.particles[1].velocity.x() = kNaN; },
         {"particles[1].velocity = (nan", "m/s"}},
        {"outside the box",
         [](S& s) { s.particles[2].position.x() = -0.002; },
         {"particles[2].position = (-0.002, 0.005", "outside wall 0",
          "every particle must start inside the walls"}},
        {"beyond the top wall",
         [](S& s) { s.particles[2].position[D - 1] = 0.0125; },
         {"particles[2].position", "outside wall " + std::to_string(2 * (D - 1) + 1)}},
        {"unknown material",
         [](S& s) { s.particles[1].material = 3; },
         {"particles[1].material = 3", "must name a material in [0, 1)"}},
        {"negative mass", [](S& s) { s.particles[1].mass = -1.0; }, {"particles[1].mass = -1 kg"}},
        {"coincident centres",
         [](S& s) { s.particles[2].position = s.particles[0].position; },
         {"particles[0].position = particles[2].position = (0.003, 0.005", "coincide"}},
    };
}

template <int D>
std::vector<BadCase<D>> materialCases() {
    using S = WorldSpec<D>;
    return {
        {"zero density",
         [](S& s) { s.materials.density[0] = 0.0; },
         {"materials.density[0] = 0 kg/m^3", "> 0"}},
        {"negative density",
         [](S& s) { s.materials.density[0] = -2650.0; },
         {"materials.density[0] = -2650 kg/m^3"}},
        {"no stiffness at all",
         [](S& s) {
             s.materials.contact[0].normalStiffness = 0.0;
             s.materials.contact[0].effectiveModulus = 0.0;
         },
         {"materials.contact[0][0].effectiveModulus = 0 Pa and .normalStiffness = 0 N/m",
          "one of them must be > 0"}},
        {"negative modulus",
         [](S& s) { s.materials.contact[0].effectiveModulus = -5e6; },
         {"materials.contact[0][0].effectiveModulus = " + fmt(-5e6) + " Pa", ">= 0"}},
        {"negative normal stiffness",
         [](S& s) { s.materials.contact[0].normalStiffness = -5.0; },
         {"materials.contact[0][0].normalStiffness = -5 N/m"}},
        {"negative friction",
         [](S& s) { s.materials.contact[0].friction = -0.1; },
         {"materials.contact[0][0].friction = -0.1", ">= 0"}},
        {"NaN friction",
         [](S& s) { s.materials.contact[0].friction = kNaN; },
         {"materials.contact[0][0].friction = nan"}},
        {"negative rolling friction",
         [](S& s) { s.materials.contact[0].rollingFriction = -0.2; },
         {"materials.contact[0][0].rollingFriction = -0.2"}},
        {"zero stiffness ratio",
         [](S& s) { s.materials.contact[0].stiffnessRatio = 0.0; },
         {"materials.contact[0][0].stiffnessRatio = 0"}},
        {"contact table of the wrong size",
         [](S& s) { s.materials.contact.push_back(s.materials.contact[0]); },
         {"materials.contact has 2 entries", "materials^2 = 1"}},
        {"asymmetric contact table",
         [](S& s) {
             s.materials.density.push_back(1000.0);
             const ContactParams c = s.materials.contact[0];
             ContactParams slippery = c;
             slippery.friction = 0.1;
             s.materials.contact = {c, c, slippery, c};
         },
         {"materials.contact[0][1] differs from materials.contact[1][0]", "symmetric"}},
        {"no materials", [](S& s) { s.materials.density.clear(); }, {"materials.density.size = 0"}},
    };
}

template <int D>
std::vector<BadCase<D>> bondCases() {
    using S = WorldSpec<D>;
    return {
        {"zero bond modulus",
         [](S& s) { s.materials.bond[0].modulus = 0.0; },
         {"materials.bond[0].modulus = 0 Pa", "> 0"}},
        {"negative tensile strength",
         [](S& s) { s.materials.bond[0].tensileStrength = -1.0; },
         {"materials.bond[0].tensileStrength = -1 Pa"}},
        {"NaN cohesion",
         [](S& s) { s.materials.bond[0].cohesion = kNaN; },
         {"materials.bond[0].cohesion = nan Pa"}},
        {"friction angle of 2 rad",
         [](S& s) { s.materials.bond[0].frictionAngle = 2.0; },
         {"materials.bond[0].frictionAngle = 2 rad", "[0, pi/2)"}},
        {"moment factor above 1",
         [](S& s) { s.materials.bond[0].momentFactor = 1.5; },
         {"materials.bond[0].momentFactor = 1.5", "[0, 1]"}},
        {"zero radius multiplier",
         [](S& s) { s.materials.bond[0].radiusMultiplier = 0.0; },
         {"materials.bond[0].radiusMultiplier = 0"}},
        {"bond to a missing particle",
         [](S& s) { s.bonds[0].b = 99; },
         {"bonds[0]: bond.b = 99: no such particle id"}},
        {"bond of a particle to itself",
         [](S& s) { s.bonds[0].b = 0; },
         {"bonds[0]: bond.a = bond.b = 0", "two bodies"}},
        {"unknown bond parameter set",
         [](S& s) { s.bonds[0].param = 3; },
         {"bonds[0]: bond.param = 3", "[0, 1)"}},
        {"the same bond twice",
         [](S& s) {
             s.bonds.push_back(BondSpec{1, 0, 0});
         },
         {"bonds[1]: bond between ids 0 and 1 already exists"}},
    };
}

template <int D>
std::vector<BadCase<D>> wallAndSettingCases() {
    using S = WorldSpec<D>;
    return {
        {"zero wall normal",
         [](S& s) { s.walls[0].normal.setZero(); },
         {"walls[0].normal = (0, 0", "must be finite and non-zero"}},
        {"NaN wall normal",
         [](S& s) { s.walls[1].normal.x() = kNaN; },
         {"walls[1].normal = (nan", "must be finite"}},
        {"unknown wall material",
         [](S& s) { s.walls[1].material = 2; },
         {"walls[1].material = 2", "must name a material in [0, 1)"}},
        {"servo without relaxation",
         [](S& s) {
             s.walls[3].servo.enabled = true;
             s.walls[3].servo.relaxation = 0.0;
         },
         {"walls[3].servo.relaxation = 0", "(0, 1]"}},
        {"zero time step",
         [](S& s) { s.settings.timeStep = 0.0; },
         {"settings.timeStep = 0 s", "must be finite and > 0"}},
        {"negative time step",
         [](S& s) { s.settings.timeStep = -1e-6; },
         {"settings.timeStep = " + fmt(-1e-6) + " s"}},
        {"NaN time step", [](S& s) { s.settings.timeStep = kNaN; }, {"settings.timeStep = nan s"}},
        {"safety factor above 1",
         [](S& s) { s.settings.safetyFactor = 1.5; },
         {"settings.safetyFactor = 1.5", "(0, 1]"}},
        {"infinite gravity",
         [](S& s) { s.settings.gravity.x() = kInf; },
         {"settings.gravity = (inf", "must be finite"}},
        {"local damping of 1",
         [](S& s) { s.settings.localDamping = 1.0; },
         {"settings.localDamping = 1", "[0, 1)"}},
        {"negative re-sort cadence",
         [](S& s) { s.settings.reorderEvery = -1; },
         {"settings.reorderEvery = -1"}},
    };
}

TEST(Validation, BadParticlesAreInvalidArgumentsNamingFieldAndValue) {
    expectEachRefused<2>(particleCases<2>());
    expectEachRefused<3>(particleCases<3>());
}

TEST(Validation, BadMaterialsAreInvalidArgumentsNamingFieldAndValue) {
    expectEachRefused<2>(materialCases<2>());
    expectEachRefused<3>(materialCases<3>());
}

TEST(Validation, BadBondsAreInvalidArgumentsNamingFieldAndValue) {
    expectEachRefused<2>(bondCases<2>());
    expectEachRefused<3>(bondCases<3>());
}

TEST(Validation, BadWallsAndSettingsAreInvalidArgumentsNamingFieldAndValue) {
    expectEachRefused<2>(wallAndSettingCases<2>());
    expectEachRefused<3>(wallAndSettingCases<3>());
}

template <int D>
void expectMutatorsRefuseBadInput() {
    auto world = World<D>::create(validSpec<D>());
    ASSERT_TRUE(world) << world.status().toString();
    const std::uint64_t before = world->stateHash();
    expectMessage(world->setRadius(0, -1e-3), StatusCode::kInvalidArgument,
                  {"radius = " + fmt(-1e-3) + " m of particle id 0", "> 0"});
    expectMessage(world->setRadius(1, 0.0), StatusCode::kInvalidArgument,
                  {"radius = 0 m of particle id 1"});
    expectMessage(world->setRadius(1, kNaN), StatusCode::kInvalidArgument, {"radius = nan m"});
    expectMessage(world->setRadius(99, 1e-3), StatusCode::kInvalidArgument,
                  {"particle id 99 does not exist"});
    expectMessage(world->setTimeStep(0.0), StatusCode::kInvalidArgument,
                  {"timeStep = 0 s", "must be finite and > 0"});
    expectMessage(world->setTimeStep(-1e-6), StatusCode::kInvalidArgument,
                  {"timeStep = " + fmt(-1e-6) + " s"});
    expectMessage(world->setTimeStep(kInf), StatusCode::kInvalidArgument, {"timeStep = inf s"});
    expectMessage(world->addBond(BondSpec{0, 7, 0}).status(), StatusCode::kInvalidArgument,
                  {"bond.b = 7: no such particle id"});
    expectMessage(world->addBond(BondSpec{2, 2, 0}).status(), StatusCode::kInvalidArgument,
                  {"bond.a = bond.b = 2"});
    expectMessage(world->addBond(BondSpec{1, 2, 5}).status(), StatusCode::kInvalidArgument,
                  {"bond.param = 5", "[0, 1)"});
    expectMessage(world->addBond(BondSpec{1, 0, 0}).status(), StatusCode::kInvalidArgument,
                  {"bond between ids 0 and 1 already exists"});
    EXPECT_EQ(world->stateHash(), before) << "a refused mutation changed the world";
    EXPECT_TRUE(world->run(10));
}

TEST(Validation, MutatorsRefuseBadInputAndLeaveTheWorldAsItWas) {
    expectMutatorsRefuseBadInput<2>();
    expectMutatorsRefuseBadInput<3>();
}

/// The stable limit of validSpec's configuration: safetyFactor × the critical estimate [s].
template <int D>
double stableLimit() {
    auto probe = World<D>::create(validSpec<D>());
    EXPECT_TRUE(probe) << probe.status().toString();
    const CriticalStep crit = probe->criticalStep();
    EXPECT_TRUE(std::isfinite(crit.timeStep));
    return probe->state().settings.safetyFactor * crit.timeStep;
}

template <int D>
void expectTimeStepAboveLimitRefusedUnlessAllowed() {
    const double limit = stableLimit<D>();
    WorldSpec<D> spec = validSpec<D>();
    spec.settings.timeStep = 1.5 * limit;
    auto refused = World<D>::create(spec);
    ASSERT_FALSE(refused);
    expectMessage(refused.status(), StatusCode::kUnstable,
                  {"settings.timeStep " + fmt(spec.settings.timeStep) +
                       " s exceeds the stable limit " + fmt(limit) + " s",
                   "allowUnstableTimeStep"});

    spec.settings.allowUnstableTimeStep = true;
    auto allowed = World<D>::create(spec);
    ASSERT_TRUE(allowed) << allowed.status().toString();
    EXPECT_EQ(allowed->state().timeStep, 1.5 * limit);

    // The mutator: refused above the limit, and the old step stays in force.
    auto world = World<D>::create(validSpec<D>());
    ASSERT_TRUE(world) << world.status().toString();
    expectMessage(world->setTimeStep(2.0 * limit), StatusCode::kUnstable,
                  {"exceeds the stable limit " + fmt(limit) + " s"});
    EXPECT_EQ(world->state().timeStep, 1e-6);
    EXPECT_EQ(world->state().settings.timeStep, 1e-6);
    EXPECT_TRUE(world->setTimeStep(0.5 * limit));
    EXPECT_EQ(world->state().timeStep, 0.5 * limit);
}

TEST(Validation, TimeStepAboveTheStableLimitIsUnstableUnlessAllowed2D) {
    expectTimeStepAboveLimitRefusedUnlessAllowed<2>();
}

TEST(Validation, TimeStepAboveTheStableLimitIsUnstableUnlessAllowed3D) {
    expectTimeStepAboveLimitRefusedUnlessAllowed<3>();
}

}  // namespace
}  // namespace rhizo
