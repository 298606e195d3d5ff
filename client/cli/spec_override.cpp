#include "client/cli/spec_override.hpp"

#include <google/protobuf/util/json_util.h>

#include <nlohmann/json.hpp>

#include "client/cli/spec_file.hpp"
#include "server/convert/field_path.hpp"

namespace rhizo::cli {

namespace {

/// `text` as JSON, or as a JSON string when it is not JSON.
nlohmann::json valueOf(const std::string& text) {
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error&) {
        return text;
    }
}

}  // namespace

bool applyOverrides(const std::vector<std::string>& sets, v1::JobSpec* spec, std::string* error) {
    if (sets.empty()) return true;
    std::string text;
    google::protobuf::util::JsonPrintOptions options;
    options.preserve_proto_field_names = true;
    if (const auto s = google::protobuf::util::MessageToJsonString(*spec, &text, options);
        !s.ok()) {
        *error = std::string(s.message());
        return false;
    }
    nlohmann::json doc = nlohmann::json::parse(text);
    for (const std::string& set : sets) {
        const auto eq = set.find('=');
        if (eq == std::string::npos || eq == 0) {
            *error = "--set " + set + ": expected path=value (e.g. specimen.seed=7)";
            return false;
        }
        const std::string path = set.substr(0, eq);
        nlohmann::json* at = server::fieldAt(doc, path, true);
        if (at == nullptr) {
            *error = "--set " + set + ": '" + path +
                     "' is not a path into the spec (a list element [k] must exist in the file)";
            return false;
        }
        *at = valueOf(set.substr(eq + 1));
    }
    v1::JobSpec changed;
    std::string why;
    if (!parseSpec(doc.dump(), "--set", &changed, &why)) {
        *error = why;
        return false;
    }
    *spec = std::move(changed);
    return true;
}

}  // namespace rhizo::cli
