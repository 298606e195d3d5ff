#include "server/convert/boundary_convert.hpp"

#include "core/scenes/stage_boundary.hpp"

namespace rhizo::server {

void resolveBoundary(v1::WallBoundary& b, double maxSpeed) {
    if (b.mode() != v1::WallBoundary::MODE_SERVO && b.mode() != v1::WallBoundary::MODE_FREE_SURFACE)
        return;
    if (!b.has_max_speed_m_per_s()) b.set_max_speed_m_per_s(maxSpeed);
    if (b.mode() == v1::WallBoundary::MODE_FREE_SURFACE && !b.has_stress_pa()) b.set_stress_pa(0.0);
}

void checkBoundary(FieldCheck& c, const std::string& field, const v1::WallBoundary& b) {
    const std::string stress = field + ".stress_pa";
    const std::string speed = field + ".max_speed_m_per_s";
    switch (b.mode()) {
        case v1::WallBoundary::MODE_RIGID:
            if (b.has_stress_pa())
                c.fail(stress, b.stress_pa(), "Pa", "a rigid wall holds no stress; leave it unset");
            if (b.has_max_speed_m_per_s())
                c.fail(speed, b.max_speed_m_per_s(), "m/s",
                       "a rigid wall does not move; leave it unset");
            return;
        case v1::WallBoundary::MODE_SERVO:
            c.range(stress, b.stress_pa(), 0.0, 1e9, "Pa", FieldCheck::kOpenLow);
            break;
        case v1::WallBoundary::MODE_FREE_SURFACE:
            if (b.stress_pa() != 0.0)
                c.fail(stress, b.stress_pa(), "Pa",
                       "a free surface holds zero stress; give MODE_SERVO for a surcharge");
            break;
        default:
            c.failText(field + ".mode",
                       "must be MODE_RIGID, MODE_SERVO or MODE_FREE_SURFACE (got " +
                           std::to_string(static_cast<int>(b.mode())) + ")");
            return;
    }
    c.range(speed, b.max_speed_m_per_s(), 0.0, 10.0, "m/s", FieldCheck::kOpenLow);
}

ServoSettings boundaryToServo(const v1::WallBoundary& b, double area) {
    if (b.mode() == v1::WallBoundary::MODE_RIGID) return rigidWall(area);
    return stressServo(b.stress_pa(), area, b.max_speed_m_per_s());
}

}  // namespace rhizo::server
