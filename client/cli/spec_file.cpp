#include "client/cli/spec_file.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/util/json_util.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "client/cli/errors.hpp"

namespace rhizo::cli {

namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;

/// "line:column" (1-based) of the byte at `offset` in `text`.
std::string lineColumn(const std::string& text, std::size_t offset) {
    offset = std::min(offset, text.size());
    int line = 1;
    std::size_t lineStart = 0;
    for (std::size_t k = 0; k < offset; ++k) {
        if (text[k] == '\n') {
            ++line;
            lineStart = k + 1;
        }
    }
    return std::to_string(line) + ":" + std::to_string(offset - lineStart + 1);
}

/// nlohmann's message without its "[json.exception...] parse error at line L, column C: " head.
std::string syntaxMessage(const std::string& what) {
    const auto at = what.find("syntax error");
    return at == std::string::npos ? what : what.substr(at);
}

std::vector<std::string> fieldNames(const Descriptor& d) {
    std::vector<std::string> names;
    for (int k = 0; k < d.field_count(); ++k) names.push_back(d.field(k)->name());
    return names;
}

/// The field `key` names: its proto name or its JSON (lowerCamel) name.
const FieldDescriptor* fieldByName(const Descriptor& d, const std::string& key) {
    if (const FieldDescriptor* f = d.FindFieldByName(key)) return f;
    for (int k = 0; k < d.field_count(); ++k) {
        if (d.field(k)->json_name() == key) return d.field(k);
    }
    return nullptr;
}

bool isWellKnown(const Descriptor& d) { return d.file()->package() == "google.protobuf"; }

/// The first key of `value` (at `path`) that names no field of `d`, as a message with the
/// nearest field's name; "" when every key is a field.
std::string unknownField(const nlohmann::json& value, const Descriptor& d, const std::string& path);

std::string unknownInValue(const nlohmann::json& value, const FieldDescriptor& f,
                           const std::string& path) {
    if (f.cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) return "";
    const Descriptor& type = *f.message_type();
    if (f.is_map()) {
        const FieldDescriptor* mapped = type.map_value();
        if (!value.is_object() || mapped->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) return "";
        for (const auto& [key, item] : value.items()) {
            const std::string found = unknownInValue(item, *mapped, path + "[" + key + "]");
            if (!found.empty()) return found;
        }
        return "";
    }
    if (f.is_repeated() && value.is_array()) {
        for (std::size_t k = 0; k < value.size(); ++k) {
            const std::string found =
                unknownField(value[k], type, path + "[" + std::to_string(k) + "]");
            if (!found.empty()) return found;
        }
        return "";
    }
    return isWellKnown(type) ? "" : unknownField(value, type, path);
}

std::string unknownField(const nlohmann::json& value, const Descriptor& d,
                         const std::string& path) {
    if (!value.is_object()) return "";
    for (const auto& [key, item] : value.items()) {
        const std::string at = path.empty() ? key : path + "." + key;
        const FieldDescriptor* f = fieldByName(d, key);
        if (f == nullptr) {
            const auto names = fieldNames(d);
            const std::string near = nearest(key, names);
            std::string all;
            for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
            return at + ": no field '" + key + "' in " + d.full_name() +
                   (near.empty() ? " (its fields: " + all + ")" : "; did you mean '" + near + "'?");
        }
        const std::string found = unknownInValue(item, *f, at);
        if (!found.empty()) return found;
    }
    return "";
}

}  // namespace

bool parseSpec(const std::string& text, const std::string& file, v1::JobSpec* spec,
               std::string* error) {
    nlohmann::json tree;
    try {
        tree = nlohmann::json::parse(text, nullptr, true, /*ignore_comments=*/true);
    } catch (const nlohmann::json::parse_error& e) {
        const std::size_t offset = e.byte > 0 ? e.byte - 1 : 0;
        *error = file + ":" + lineColumn(text, offset) + ": " + syntaxMessage(e.what());
        return false;
    }
    // The tree again without its comments: protobuf's JSON parser takes none.
    const auto parsed = google::protobuf::util::JsonStringToMessage(tree.dump(), spec);
    if (parsed.ok()) return true;
    const std::string unknown = unknownField(tree, *v1::JobSpec::descriptor(), "");
    *error = file + ": " + (unknown.empty() ? std::string(parsed.message()) : unknown);
    return false;
}

bool readSpecFile(const std::string& file, v1::JobSpec* spec, std::string* error) {
    if (file == "-") {
        std::stringstream text;
        text << std::cin.rdbuf();
        return parseSpec(text.str(), "<stdin>", spec, error);
    }
    std::ifstream in(file);
    if (!in) {
        *error = "cannot read " + file + ": " + std::strerror(errno);
        return false;
    }
    std::stringstream text;
    text << in.rdbuf();
    return parseSpec(text.str(), file, spec, error);
}

}  // namespace rhizo::cli
