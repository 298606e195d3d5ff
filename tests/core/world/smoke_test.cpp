#include <gtest/gtest.h>

#include "core/world/world.hpp"

namespace rhizo {
TEST(World, TwoDisksCollideAndSeparate) {
    WorldSpec<2> spec;
    spec.settings.timeStep = 1e-6;
    spec.materials.density = {2500};
    ContactParams c;
    c.normalStiffness = 1e5;
    c.shearStiffness = 1e5 / 3.5;
    spec.materials.contact = {c};
    ParticleSpec<2> a, b;
    a.radius = b.radius = 1e-3;
    a.position = {0, 0};
    b.position = {2.5e-3, 0};
    a.velocity = {0.1, 0};
    b.velocity = {-0.1, 0};
    spec.particles = {a, b};
    auto world = World<2>::create(spec, 1);
    ASSERT_TRUE(world) << world.status().toString();
    ASSERT_TRUE(world->run(20000)) ;
    EXPECT_NEAR(world->state().particles.velocity[world->indexOf(1)].x(), 0.1, 1e-6);
}
}  // namespace rhizo
