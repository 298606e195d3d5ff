#include "core/walls/servo.hpp"

#include <algorithm>

namespace rhizo {

double servoSpeed(const ServoSettings& settings, double pressing, double stiffness,
                  double timeStep) noexcept {
    const ServoSettings& s = settings;
    const double error = pressing - s.target();
    double speed = stiffness > 0.0 ? s.relaxation * error / (stiffness * timeStep)
                                   : (error > 0.0 ? s.maxSpeed : -s.maxSpeed);
    return std::clamp(speed, -s.maxSpeed, s.maxSpeed);
}

}  // namespace rhizo
