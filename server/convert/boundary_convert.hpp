#pragma once
/// rhizo.v1.WallBoundary → the core's ServoSettings of one wall during a stage
/// (core/scenes/stage_boundary.hpp): a growth's lid and side, a pull's lid. `resolveBoundary`
/// fills the unset numbers of a boundary that is set, `checkBoundary` checks them under the
/// field's path ("growth.lid.max_speed_m_per_s = -1 m/s: must be in (0, 10] m/s"),
/// `boundaryToServo` converts a checked one. Thread-safety: pure functions.

#include <string>

#include "core/walls/wall.hpp"
#include "rhizo/v1/jobs.pb.h"
#include "server/convert/field_check.hpp"

namespace rhizo::server {

/// The speed cap of a growth's wall servo when max_speed_m_per_s is unset [m/s].
inline constexpr double kBoundarySpeed = 0.1;

/// Fills a servo's unset max_speed_m_per_s with `maxSpeed` [m/s] and a free surface's stress
/// with 0; a rigid wall's fields stay unset.
void resolveBoundary(v1::WallBoundary& boundary, double maxSpeed);

/// Checks a resolved boundary, its fields named `field`.mode, `field`.stress_pa, ... under c's
/// path; the first failure stays in c.
void checkBoundary(FieldCheck& c, const std::string& field, const v1::WallBoundary& boundary);

/// The servo of a checked boundary on a wall of `area` [m²] (2D: m per metre): rigid is the servo
/// off, a free surface a servo at zero stress.
ServoSettings boundaryToServo(const v1::WallBoundary& boundary, double area);

}  // namespace rhizo::server
