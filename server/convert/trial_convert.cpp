#include "server/convert/trial_convert.hpp"

#include "core/scenes/pullout/pullout.hpp"
#include "core/scenes/shear/direct_shear.hpp"

namespace rhizo::server {

Status resolvePullout(v1::PulloutSpec& p, int roots, const std::string& path,
                      const Limits& limits) {
    FieldCheck c(path);
    const PulloutSpec<2> d;  // the core's defaults (the same in 3D)
    if (!p.has_root()) p.set_root(0);
    if (!p.has_clamp_nodes()) p.set_clamp_nodes(d.clamp.nodes);
    if (!p.has_pull_velocity_m_per_s()) p.set_pull_velocity_m_per_s(d.velocity);
    if (!p.has_max_displacement_m()) p.set_max_displacement_m(d.maxDisplacement);
    if (!p.has_stop_force_fraction()) p.set_stop_force_fraction(d.stopForceFraction);
    if (!p.has_max_steps()) p.set_max_steps(d.maxSteps);
    c.range("root", p.root(), 0.0, roots - 1.0)
        .range("clamp_nodes", p.clamp_nodes(), 1.0, 1000.0)
        .range("pull_velocity_m_per_s", p.pull_velocity_m_per_s(), 0.0, 10.0, "m/s",
               FieldCheck::kOpenLow)
        .range("max_displacement_m", p.max_displacement_m(), 0.0, 10.0, "m", FieldCheck::kOpenLow)
        .range("stop_force_fraction", p.stop_force_fraction(), 0.0, 1.0, "", FieldCheck::kOpenHigh)
        .range("max_steps", static_cast<double>(p.max_steps()), 1.0, 1e15);
    if (p.pull_direction_size() > 0) {
        double n = 0.0;
        for (double v : p.pull_direction()) n += v * v;
        if (!(n > 0.0))
            c.failText("pull_direction", "must be non-zero (or empty: along the top segment)");
    }
    if (c.ok() && p.max_steps() > limits.maxSteps) {
        c.fail("max_steps", static_cast<double>(p.max_steps()), "",
               "exceeds the server's limit of " + std::to_string(limits.maxSteps) +
                   " steps (--max-steps)",
               StatusCode::kResourceExhausted);
    }
    return c.status();
}

Status resolveShear(v1::ShearSpec& s, const std::vector<double>& box, const std::string& path,
                    const Limits& limits) {
    FieldCheck c(path);
    const DirectShearSpec<2> d;  // the core's defaults (the same in 3D)
    const double height = box.empty() ? 0.0 : box.back();
    if (!s.has_split_height_m()) s.set_split_height_m(0.5 * height);
    if (!s.has_normal_stress_pa()) s.set_normal_stress_pa(d.normalStress);
    if (!s.has_shear_velocity_m_per_s()) s.set_shear_velocity_m_per_s(d.shearVelocity);
    if (!s.has_max_displacement_m()) s.set_max_displacement_m(d.maxDisplacement);
    if (!s.has_max_steps()) s.set_max_steps(d.maxSteps);
    c.range("split_height_m", s.split_height_m(), 0.0, height, "m", FieldCheck::kOpen)
        .range("normal_stress_pa", s.normal_stress_pa(), 0.0, 1e9, "Pa")
        .range("shear_velocity_m_per_s", s.shear_velocity_m_per_s(), 0.0, 10.0, "m/s",
               FieldCheck::kOpenLow)
        .range("max_displacement_m", s.max_displacement_m(), 0.0, box.empty() ? 0.0 : 0.5 * box[0],
               "m", FieldCheck::kOpenLow)
        .range("max_steps", static_cast<double>(s.max_steps()), 1.0, 1e15);
    if (c.ok() && s.max_steps() > limits.maxSteps) {
        c.fail("max_steps", static_cast<double>(s.max_steps()), "",
               "exceeds the server's limit of " + std::to_string(limits.maxSteps) +
                   " steps (--max-steps)",
               StatusCode::kResourceExhausted);
    }
    return c.status();
}

}  // namespace rhizo::server
