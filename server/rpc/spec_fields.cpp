#include "server/rpc/spec_fields.hpp"

#include <google/protobuf/descriptor.h>

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <utility>

#include "server/convert/spec_json.hpp"

namespace rhizo::server {

namespace {

using json = nlohmann::ordered_json;

/// Appends the leaves under `value` (at `path`) to `out`.
void leaves(const json& value, const std::string& path,
            std::vector<std::pair<std::string, json>>& out) {
    if (value.is_object()) {
        for (const auto& [key, item] : value.items())
            leaves(item, path.empty() ? key : path + "." + key, out);
    } else if (value.is_array()) {
        for (std::size_t k = 0; k < value.size(); ++k)
            leaves(value[k], path + "[" + std::to_string(k) + "]", out);
    } else {
        out.emplace_back(path, value);
    }
}

/// The last name of a path ("growth.roots[0].diameter_m" → "diameter_m", "box_m[1]" → "box_m").
std::string lastName(const std::string& path) {
    std::string name =
        path.substr(path.find_last_of('.') == std::string::npos ? 0 : path.find_last_of('.') + 1);
    return name.substr(0, name.find('['));
}

/// The proto field a leaf's path names ("specimen.soil.model"), walking JobSpec's descriptor;
/// nullptr when a name is not a field (a map key, or a path from elsewhere).
const google::protobuf::FieldDescriptor* fieldAt(const std::string& path) {
    const google::protobuf::Descriptor* d = v1::JobSpec::descriptor();
    const google::protobuf::FieldDescriptor* f = nullptr;
    for (std::size_t at = 0; at <= path.size();) {
        std::size_t end = path.find('.', at);
        if (end == std::string::npos) end = path.size();
        const std::string part = path.substr(at, end - at);
        if (d == nullptr) return nullptr;
        f = d->FindFieldByName(part.substr(0, part.find('[')));
        if (f == nullptr) return nullptr;
        d = f->message_type();
        at = end + 1;
    }
    return f;
}

/// An enum field's value names, in declaration order (from the proto's descriptor).
void addChoices(const std::string& path, v1::SpecField& out) {
    const google::protobuf::FieldDescriptor* f = fieldAt(path);
    if (f == nullptr || f->enum_type() == nullptr) return;
    const google::protobuf::EnumDescriptor* e = f->enum_type();
    for (int k = 0; k < e->value_count(); ++k) out.add_choices(e->value(k)->name());
}

}  // namespace

std::string unitOfName(const std::string& name) {
    // Longest suffix first: "_m_per_s" before "_s", "_rad_per_m" before "_m".
    static const std::array<std::pair<const char*, const char*>, 9> kSuffixes = {{
        {"_kg_per_m3", "kg/m³"},
        {"_m_per_s2", "m/s²"},
        {"_rad_per_m", "rad/m"},
        {"_m_per_s", "m/s"},
        {"_m_per_m", "m/m"},
        {"_rad", "rad"},
        {"_pa", "Pa"},
        {"_s", "s"},
        {"_m", "m"},
    }};
    for (const auto& [suffix, unit] : kSuffixes) {
        const std::string s = suffix;
        if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
            return unit;
    }
    return "";
}

std::vector<v1::SpecField> specFields(const v1::JobSpec& resolved,
                                      const std::vector<CheckedRange>& ranges) {
    std::map<std::string, const CheckedRange*> byPath;
    for (const CheckedRange& r : ranges) byPath.emplace(r.path, &r);  // the first one stays
    std::vector<std::pair<std::string, json>> all;
    leaves(json::parse(toJson(resolved)), "", all);
    std::vector<v1::SpecField> fields;
    for (const auto& [path, value] : all) {
        v1::SpecField f;
        f.set_path(path);
        f.set_value_json(value.dump());
        f.set_unit(unitOfName(lastName(path)));
        addChoices(path, f);
        if (auto it = byPath.find(path); it != byPath.end()) {
            const CheckedRange& r = *it->second;
            if (!r.unit.empty()) f.set_unit(r.unit);
            f.set_has_range(true);
            f.set_min(r.lo);
            f.set_max(r.hi);
            f.set_min_open(r.bounds == FieldCheck::kOpenLow || r.bounds == FieldCheck::kOpen);
            f.set_max_open(r.bounds == FieldCheck::kOpenHigh || r.bounds == FieldCheck::kOpen);
            f.set_range(FieldCheck::interval(r.lo, r.hi, r.unit, r.bounds));
        }
        fields.push_back(std::move(f));
    }
    return fields;
}

std::vector<v1::SpecField> requestFields(const v1::JobSpec& request,
                                         const std::vector<CheckedRange>& ranges) {
    // A sweep's converters check its first child ("sweep.children[0].specimen.porosity"): the
    // base's field ("sweep.base.specimen.porosity") has that child's range.
    static const std::string kChild = "sweep.children[0].", kBase = "sweep.base.";
    std::vector<CheckedRange> all = ranges;
    for (const CheckedRange& r : ranges) {
        if (r.path.rfind(kChild, 0) != 0) continue;
        CheckedRange base = r;
        base.path = kBase + r.path.substr(kChild.size());
        all.push_back(std::move(base));
    }
    return specFields(request, all);
}

}  // namespace rhizo::server
