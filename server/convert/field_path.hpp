#pragma once
/// The one path syntax into a spec's JSON form (proto field names, '.' between fields, [k] for a
/// list element that exists), e.g. "growth.roots[0].diameter_m": sweep axes, the sweep's summary
/// and `rhizo submit --set` walk it with `fieldAt`. Header-only (nlohmann/json alone) so the
/// client shares it. Thread-safety: pure functions.

#include <nlohmann/json.hpp>
#include <string>

namespace rhizo::server {

namespace detail {

/// fieldAt's walk for a json or a const json (which is never created into).
template <class Json>
Json* walkFieldPath(Json& doc, const std::string& field, bool create) {
    Json* at = &doc;
    std::size_t pos = 0;
    while (pos < field.size()) {
        const std::size_t end = field.find_first_of(".[", pos);
        const std::string name = field.substr(pos, end - pos);
        if (!name.empty()) {
            const bool makeObject = create && at->is_null();  // a message the spec left unset
            if (!(at->is_object() || makeObject) || (!create && !at->contains(name))) {
                return nullptr;
            }
            at = &(*at)[name];
        }
        if (end == std::string::npos) break;
        if (field[end] == '[') {
            const std::size_t close = field.find(']', end);
            if (close == std::string::npos || !at->is_array()) return nullptr;
            const std::string digits = field.substr(end + 1, close - end - 1);
            if (digits.empty() || digits.size() > 9 ||
                digits.find_first_not_of("0123456789") != std::string::npos)
                return nullptr;
            const std::size_t index = std::stoul(digits);
            if (index >= at->size()) return nullptr;
            at = &(*at)[index];
            pos = close + 1;
            if (pos < field.size() && field[pos] == '.') ++pos;
        } else {
            pos = end + 1;
        }
    }
    return at;
}

}  // namespace detail

/// The element a field path names in `doc`; nullptr when a step is missing (unless `create`:
/// then missing object members, and unset messages on the way, are made), a list index is not a number or out of range, or a
/// step is not an object or a list.
inline nlohmann::json* fieldAt(nlohmann::json& doc, const std::string& field, bool create) {
    return detail::walkFieldPath(doc, field, create);
}
inline const nlohmann::json* fieldAt(const nlohmann::json& doc, const std::string& field) {
    return detail::walkFieldPath(doc, field, false);
}

}  // namespace rhizo::server
