#include "core/walls/wall_motion.hpp"

#include "core/walls/servo.hpp"

namespace rhizo {

template <int D>
void sumWallForces(WorldState<D>& w) {
    auto& walls = w.walls;
    const auto& wp = w.wallPairs;
    for (std::size_t k = 0; k < walls.size(); ++k) {
        walls.force[k].setZero();
        walls.contactStiffness[k] = 0.0;
    }
    for (std::size_t c = 0; c < wp.size(); ++c) {
        walls.force[wp.wall[c]] += wp.forceOnWall[c];
        walls.contactStiffness[wp.wall[c]] += wp.normalStiffness[c];
    }
}

template <int D>
double moveWalls(WorldState<D>& w) {
    auto& walls = w.walls;
    double work = 0.0;
    const double dt = w.timeStep;
    for (std::size_t k = 0; k < walls.size(); ++k) {
        WallSpec<D>& wall = walls.spec[k];
        if (wall.servo.enabled) {
            const double pressing = -walls.force[k].dot(wall.normal);  // compressive, ≥ 0 usually
            const double speed = servoSpeed(wall.servo, pressing, walls.contactStiffness[k], dt);
            wall.velocity = -speed * wall.normal;  // positive speed retreats from the particles
        }
        // The particles receive −force; the wall moves by v·Δt.
        work += -walls.force[k].dot(wall.velocity) * dt;
        const Vec<D> step = dt * wall.velocity;
        wall.point += step;
        walls.displacementSinceBuild[k] += step;
    }
    return work;
}

template void sumWallForces<2>(WorldState<2>&);
template void sumWallForces<3>(WorldState<3>&);
template double moveWalls<2>(WorldState<2>&);
template double moveWalls<3>(WorldState<3>&);

}  // namespace rhizo
