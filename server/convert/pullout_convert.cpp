#include "server/convert/pullout_convert.hpp"

#include "server/convert/boundary_convert.hpp"

namespace rhizo::server {

Status checkPulloutFields(const v1::PulloutSpec& p, const std::string& path, const Limits& limits) {
    FieldCheck c(path);
    c.range("clamp_nodes", p.clamp_nodes(), 1.0, 1000.0)
        .range("pull_velocity_m_per_s", p.pull_velocity_m_per_s(), 0.0, 10.0, "m/s",
               FieldCheck::kOpenLow)
        .range("max_displacement_m", p.max_displacement_m(), 0.0, 10.0, "m", FieldCheck::kOpenLow)
        .range("stop_force_fraction", p.stop_force_fraction(), 0.0, 1.0, "", FieldCheck::kOpenHigh)
        .range("max_steps", static_cast<double>(p.max_steps()), 1.0, 1e15);
    if (p.has_lid()) checkBoundary(c, "lid", p.lid());
    if (p.pull_direction_size() > 0) {
        double n = 0.0;
        for (double v : p.pull_direction()) n += v * v;
        if (!(n > 0.0) || !std::isfinite(n))
            c.failText("pull_direction",
                       "must be finite and non-zero (or empty: along the top segment)");
    }
    if (c.ok() && p.max_steps() > limits.maxSteps) {
        c.fail("max_steps", static_cast<double>(p.max_steps()), "",
               "exceeds the server's limit of " + std::to_string(limits.maxSteps) +
                   " steps (--max-steps)",
               StatusCode::kResourceExhausted);
    }
    return c.status();
}

template <int D>
Result<PulloutSpec<D>> pulloutToCore(const v1::PulloutSpec& p, const std::string& path,
                                     const Limits& limits) {
    RHIZO_RETURN_IF_ERROR(checkPulloutFields(p, path, limits));
    if (p.pull_direction_size() != 0 && p.pull_direction_size() != D) {
        return FieldCheck(path)
            .failText("pull_direction",
                      "needs " + std::to_string(D) + " values (or none: along the top segment)")
            .status();
    }
    PulloutSpec<D> c;
    c.clamp.root = p.root();
    c.clamp.nodes = p.clamp_nodes();
    if (p.pull_direction_size() == D) {
        c.directionMode = PullDirection::kGiven;
        for (int a = 0; a < D; ++a) c.direction[a] = p.pull_direction(a);
        c.direction.normalize();
    }
    c.velocity = p.pull_velocity_m_per_s();
    c.maxDisplacement = p.max_displacement_m();
    c.stopForceFraction = p.stop_force_fraction();
    c.maxSteps = p.max_steps();
    if (Status core = validatePulloutNumbers(c); !core) {
        return Status(core.code(), path + " (as the core reads it): " + core.message());
    }
    return c;
}

std::optional<ServoSettings> pullLidToCore(const v1::PulloutSpec& p, double area) {
    if (!p.has_lid()) return std::nullopt;
    return boundaryToServo(p.lid(), area);
}

template Result<PulloutSpec<2>> pulloutToCore<2>(const v1::PulloutSpec&, const std::string&,
                                                 const Limits&);
template Result<PulloutSpec<3>> pulloutToCore<3>(const v1::PulloutSpec&, const std::string&,
                                                 const Limits&);

}  // namespace rhizo::server
