#include "server/convert/sweep_expand.hpp"

#include <nlohmann/json.hpp>

#include "server/convert/spec_json.hpp"

namespace rhizo::server {

using nlohmann::json;

namespace {

/// Sets the field `field` of `doc` to `value`; a path the spec does not have is refused naming
/// `where` (an axis or a linked field).
Status setField(json& doc, const std::string& field, double value, const std::string& where,
                FieldCheck& check) {
    json* at = fieldAt(doc, field, true);
    if (!at) {
        return check.failText(where + ".field", "'" + field + "' is not a path into the base spec")
            .status();
    }
    *at = value;
    return Status::ok();
}

}  // namespace

Result<std::vector<v1::JobSpec>> expandSweep(const v1::SweepSpec& sweep, const std::string& path,
                                             const Limits& limits) {
    FieldCheck check(path);
    if (sweep.base().kind_case() == v1::JobSpec::KIND_NOT_SET) {
        return check.failText("base", "needs a specimen, growth, pullout or shear spec").status();
    }
    if (sweep.base().has_sweep())
        return check.failText("base", "cannot itself be a sweep").status();
    if (sweep.axes_size() == 0)
        return check.failText("axes", "at least one axis is needed").status();
    std::size_t total = 1;
    for (int a = 0; a < sweep.axes_size(); ++a) {
        const auto& axis = sweep.axes(a);
        const std::string p = "axes[" + std::to_string(a) + "]";
        if (axis.field().empty()) check.failText(p + ".field", "must name a spec field");
        if (axis.values_size() == 0) check.failText(p + ".values", "at least one value is needed");
        for (int l = 0; l < axis.linked_size(); ++l) {
            const auto& link = axis.linked(l);
            const std::string q = p + ".linked[" + std::to_string(l) + "]";
            if (link.field().empty()) check.failText(q + ".field", "must name a spec field");
            if (link.values_size() != axis.values_size()) {
                check.failText(q + ".values", "needs as many values as the axis (" +
                                                  std::to_string(axis.values_size()) + "), has " +
                                                  std::to_string(link.values_size()));
            }
        }
        total *= static_cast<std::size_t>(std::max(1, axis.values_size()));
    }
    if (!check.ok()) return check.status();
    const std::size_t cap =
        std::min<std::size_t>(kMaxSweepChildren, static_cast<std::size_t>(limits.maxQueuedJobs));
    if (total > cap) {
        return check
            .fail("axes", static_cast<double>(total), "children",
                  "at most " + std::to_string(cap) + " children per sweep",
                  StatusCode::kResourceExhausted)
            .status();
    }
    const json base = json::parse(toJson(sweep.base()));
    std::vector<v1::JobSpec> children;
    for (std::size_t k = 0; k < total; ++k) {
        json doc = base;
        std::size_t rest = k;
        for (int a = sweep.axes_size() - 1; a >= 0; --a) {  // last axis fastest
            const auto& axis = sweep.axes(a);
            const auto n = static_cast<std::size_t>(axis.values_size());
            const int value = static_cast<int>(rest % n);
            const std::string p = "axes[" + std::to_string(a) + "]";
            RHIZO_RETURN_IF_ERROR(setField(doc, axis.field(), axis.values(value), p, check));
            for (int l = 0; l < axis.linked_size(); ++l) {
                RHIZO_RETURN_IF_ERROR(setField(doc, axis.linked(l).field(),
                                               axis.linked(l).values(value),
                                               p + ".linked[" + std::to_string(l) + "]", check));
            }
            rest /= n;
        }
        v1::JobSpec child;
        const Status parsed = fromJson(doc.dump(), child, path + ".axes");
        if (!parsed) return parsed;
        children.push_back(std::move(child));
    }
    return children;
}

}  // namespace rhizo::server
