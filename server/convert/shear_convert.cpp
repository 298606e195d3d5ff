#include "server/convert/shear_convert.hpp"

#include <algorithm>

namespace rhizo::server {

Status checkShearFields(const v1::ShearSpec& s, const std::vector<double>& box,
                        const std::string& path, const Limits& limits) {
    FieldCheck c(path);
    const double height = box.empty() ? 0.0 : box.back();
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

template <int D>
Result<DirectShearSpec<D>> shearToCore(const v1::ShearSpec& s, const std::vector<double>& box,
                                       const std::string& path, const Limits& limits, int threads) {
    if (box.size() != static_cast<std::size_t>(D)) {
        return FieldCheck(path)
            .failText("", "the specimen's box has " + std::to_string(box.size()) +
                              " axes, the shear runs in " + std::to_string(D) + "D")
            .status();
    }
    RHIZO_RETURN_IF_ERROR(checkShearFields(s, box, path, limits));
    DirectShearSpec<D> c;
    c.splitHeight = s.split_height_m();
    c.normalStress = s.normal_stress_pa();
    c.shearVelocity = s.shear_velocity_m_per_s();
    c.maxDisplacement = s.max_displacement_m();
    c.sampleInterval = std::min(c.sampleInterval, c.maxDisplacement);
    c.maxSteps = s.max_steps();
    c.threads = threads;
    return c;
}

template Result<DirectShearSpec<2>> shearToCore<2>(const v1::ShearSpec&, const std::vector<double>&,
                                                   const std::string&, const Limits&, int);
template Result<DirectShearSpec<3>> shearToCore<3>(const v1::ShearSpec&, const std::vector<double>&,
                                                   const std::string&, const Limits&, int);

}  // namespace rhizo::server
