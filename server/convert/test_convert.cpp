#include "server/convert/test_convert.hpp"

namespace rhizo::server {

Status resolvePullout(v1::PulloutSpec& p, int roots, const std::string& path,
                      const Limits& limits) {
    FieldCheck c(path);
    if (!p.has_root()) p.set_root(0);
    if (!p.has_clamp_nodes()) p.set_clamp_nodes(1);
    if (!p.has_stop_force_fraction()) p.set_stop_force_fraction(0.2);
    if (!p.has_max_steps()) p.set_max_steps(2'000'000);
    if (!p.has_pull_velocity_m_per_s()) c.failText("pull_velocity_m_per_s", "must be set (> 0 m/s)");
    if (!p.has_max_displacement_m()) c.failText("max_displacement_m", "must be set (> 0 m)");
    c.range("root", p.root(), 0.0, roots - 1.0)
        .range("clamp_nodes", p.clamp_nodes(), 1.0, 1000.0)
        .range("pull_velocity_m_per_s", p.pull_velocity_m_per_s(), 0.0, 10.0, "m/s",
               FieldCheck::kOpenLow)
        .range("max_displacement_m", p.max_displacement_m(), 0.0, 10.0, "m", FieldCheck::kOpenLow)
        .range("stop_force_fraction", p.stop_force_fraction(), 0.0, 1.0, "", FieldCheck::kOpen)
        .range("max_steps", static_cast<double>(p.max_steps()), 1.0,
               static_cast<double>(limits.maxSteps));
    if (p.pull_direction_size() > 0) {
        double n = 0.0;
        for (double v : p.pull_direction()) n += v * v;
        if (!(n > 0.0)) c.failText("pull_direction", "must be non-zero (or empty)");
    }
    return c.status();
}

Status resolveShear(v1::ShearSpec& s, const std::vector<double>& box, const std::string& path,
                    const Limits& limits) {
    FieldCheck c(path);
    if (!s.has_max_steps()) s.set_max_steps(2'000'000);
    if (!s.has_split_height_m()) c.failText("split_height_m", "must be set (inside the box)");
    if (!s.has_normal_stress_pa()) c.failText("normal_stress_pa", "must be set (>= 0 Pa)");
    if (!s.has_shear_velocity_m_per_s()) c.failText("shear_velocity_m_per_s", "must be set (> 0 m/s)");
    if (!s.has_max_displacement_m()) c.failText("max_displacement_m", "must be set (> 0 m)");
    const double height = box.empty() ? 0.0 : box.back();
    c.range("split_height_m", s.split_height_m(), 0.0, height, "m", FieldCheck::kOpen)
        .range("normal_stress_pa", s.normal_stress_pa(), 0.0, 1e9, "Pa")
        .range("shear_velocity_m_per_s", s.shear_velocity_m_per_s(), 0.0, 10.0, "m/s",
               FieldCheck::kOpenLow)
        .range("max_displacement_m", s.max_displacement_m(), 0.0, box.empty() ? 0.0 : box[0],
               "m", FieldCheck::kOpenLow)
        .range("max_steps", static_cast<double>(s.max_steps()), 1.0,
               static_cast<double>(limits.maxSteps));
    return c.status();
}

}  // namespace rhizo::server
