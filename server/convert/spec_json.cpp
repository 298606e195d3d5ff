#include "server/convert/spec_json.hpp"

#include <google/protobuf/util/json_util.h>

#include <cstdio>
#include <regex>

#include "core/base/hasher.hpp"

namespace rhizo::server {

std::string toJson(const google::protobuf::Message& message) {
    google::protobuf::util::JsonPrintOptions options;
    options.preserve_proto_field_names = true;
    options.always_print_primitive_fields = true;
    std::string out;
    (void)google::protobuf::util::MessageToJsonString(message, &out, options);
    return out;
}

Status fromJson(const std::string& json, google::protobuf::Message& message,
                const std::string& what) {
    google::protobuf::util::JsonParseOptions options;
    options.ignore_unknown_fields = false;
    const auto s = google::protobuf::util::JsonStringToMessage(json, &message, options);
    if (s.ok()) return Status::ok();
    // The reader names some fields as "(parent.path) field: ..."; name them by their path.
    static const std::regex split(R"(^\(([^)]*)\) ([A-Za-z0-9_]+): )");
    const std::string text(s.message());
    return invalidArgument(
        what + ": " +
        std::regex_replace(text, split, "$1.$2: ", std::regex_constants::format_first_only));
}

std::string specHash(const std::string& modelVersion, int kind, const std::string& json,
                     const std::vector<std::string>& inputHashes) {
    Hasher h;
    auto add = [&](const std::string& s) {
        h.bytes(s.data(), s.size());
        h.bytes("\n", 1);
    };
    add(modelVersion);
    add(std::to_string(kind));
    add(json);
    for (const auto& i : inputHashes) add(i);
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h.digest()));
    return text;
}

}  // namespace rhizo::server
