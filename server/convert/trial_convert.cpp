#include "server/convert/trial_convert.hpp"

#include "core/scenes/stage_boundary.hpp"
#include "server/convert/boundary_convert.hpp"
#include "server/convert/fidelity_convert.hpp"
#include "server/convert/pullout_convert.hpp"
#include "server/convert/shear_convert.hpp"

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
    // A pull's lid follows the soil the root drags up (stage_boundary.hpp, pullLidSpeed).
    if (p.has_lid())
        resolveBoundary(*p.mutable_lid(), pullLidSpeed(kBoundarySpeed, p.pull_velocity_m_per_s()));
    c.range("root", p.root(), 0.0, roots - 1.0);
    if (!c.ok()) return c.status();
    v1::Fidelity preset = p.fidelity();  // fidelity_convert.hpp
    RHIZO_RETURN_IF_ERROR(resolveFidelity(preset, *p.mutable_fidelity_knobs(), path));
    p.set_fidelity(preset);
    return checkPulloutFields(p, path, limits);  // the other fields: pullout_convert.hpp
}

Status resolveShear(v1::ShearSpec& s, const std::vector<double>& box, const std::string& path,
                    const Limits& limits) {
    const DirectShearSpec<2> d;  // the core's defaults (the same in 3D)
    const double height = box.empty() ? 0.0 : box.back();
    if (!s.has_split_height_m()) s.set_split_height_m(0.5 * height);
    if (!s.has_normal_stress_pa()) s.set_normal_stress_pa(d.normalStress);
    if (!s.has_shear_velocity_m_per_s()) s.set_shear_velocity_m_per_s(d.shearVelocity);
    if (!s.has_max_displacement_m()) s.set_max_displacement_m(d.maxDisplacement);
    if (!s.has_max_steps()) s.set_max_steps(d.maxSteps);
    return checkShearFields(s, box, path, limits);  // shear_convert.hpp
}

}  // namespace rhizo::server
