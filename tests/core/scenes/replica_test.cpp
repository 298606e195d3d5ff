// Replicas (core/scenes/replica.hpp): replica 0 is the state as it is; replica r > 0 moves
// every free body's velocity by at most the kick per component, the same way each time and at
// any thread count, and nothing else.
#include "core/scenes/replica.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/core/rooted_soil.hpp"

namespace rhizo {
namespace {

World<2> tinySoil(int threads) {
    auto soil = World<2>::loadCheckpoint(test::tinySoilCheckpoint(), threads);
    EXPECT_TRUE(soil) << soil.status().toString();
    return std::move(*soil);
}

TEST(Replica, ZeroIsTheStateAsItIs) {
    World<2> world = tinySoil(1);
    const auto before = world.stateHash();
    ASSERT_TRUE(disturbIntoReplica(world, 0));
    EXPECT_EQ(world.stateHash(), before);
}

TEST(Replica, EachFreeBodyMovesByAtMostTheKickTheSameWayAtAnyThreadCount) {
    World<2> base = tinySoil(1);
    World<2> one = tinySoil(1);
    World<2> two = tinySoil(2);
    constexpr double kKick = 1e-6;  // [m/s]
    ASSERT_TRUE(disturbIntoReplica(one, 3, kKick));
    ASSERT_TRUE(disturbIntoReplica(two, 3, kKick));
    EXPECT_EQ(one.stateHash(), two.stateHash());
    EXPECT_NE(one.stateHash(), base.stateHash());
    const auto& a = base.state().particles;
    const auto& b = one.state().particles;
    int moved = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const Vec2 dv = b.velocity[i] - a.velocity[i];
        EXPECT_EQ(b.position[i], a.position[i]);
        if (a.motion[i] != Motion::kFree) {
            EXPECT_EQ(dv, Vec2::Zero());
            continue;
        }
        EXPECT_LE(std::fabs(dv.x()), kKick * (1.0 + 1e-9));
        EXPECT_LE(std::fabs(dv.y()), kKick * (1.0 + 1e-9));
        if (dv != Vec2::Zero()) ++moved;
    }
    EXPECT_GT(moved, 100);
    // Another replica is another disturbance.
    World<2> other = tinySoil(1);
    ASSERT_TRUE(disturbIntoReplica(other, 4, kKick));
    EXPECT_NE(other.stateHash(), one.stateHash());
}

TEST(Replica, ANegativeKickIsRefusedNamingIt) {
    World<2> world = tinySoil(1);
    const Status s = disturbIntoReplica(world, 1, -1e-6);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
    EXPECT_NE(s.message().find("replica kick"), std::string::npos) << s.toString();
}

}  // namespace
}  // namespace rhizo
