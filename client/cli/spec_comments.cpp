#include "client/cli/spec_comments.hpp"

#include <map>
#include <nlohmann/json.hpp>

namespace rhizo::cli {

namespace {

using json = nlohmann::ordered_json;
using Table = std::map<std::string, const v1::SpecField*>;

bool isScalarArray(const json& v) {
    if (!v.is_array() || v.empty()) return false;
    for (const auto& item : v)
        if (item.is_structured()) return false;
    return true;
}

/// The text of `v` at `path`, `depth` levels in; a leaf's comment is appended by the caller.
void print(const json& v, const std::string& path, int depth, const Table& table, std::string& out);

/// One member or element: its text, the comma, then the comment of a leaf.
void printItem(const json& v, const std::string& path, int depth, bool last, const Table& table,
               std::string& out) {
    print(v, path, depth, table, out);
    if (!last) out += ",";
    if (!v.is_structured() || isScalarArray(v)) {
        auto it = table.find(isScalarArray(v) ? path + "[0]" : path);
        const std::string c = it == table.end() ? "" : fieldComment(*it->second);
        if (!c.empty()) out += "  // " + c;
    }
    out += "\n";
}

void print(const json& v, const std::string& path, int depth, const Table& table,
           std::string& out) {
    const std::string pad(static_cast<std::size_t>(2 * (depth + 1)), ' ');
    const std::string end(static_cast<std::size_t>(2 * depth), ' ');
    if (v.is_object() && !v.empty()) {
        out += "{\n";
        std::size_t k = 0;
        for (const auto& [key, item] : v.items()) {
            out += pad + json(key).dump() + ": ";
            printItem(item, path.empty() ? key : path + "." + key, depth + 1, ++k == v.size(),
                      table, out);
        }
        out += end + "}";
    } else if (v.is_array() && !v.empty() && !isScalarArray(v)) {
        out += "[\n";
        for (std::size_t k = 0; k < v.size(); ++k) {
            out += pad;
            printItem(v[k], path + "[" + std::to_string(k) + "]", depth + 1, k + 1 == v.size(),
                      table, out);
        }
        out += end + "]";
    } else if (isScalarArray(v)) {
        out += "[";
        for (std::size_t k = 0; k < v.size(); ++k) out += (k ? ", " : "") + v[k].dump();
        out += "]";
    } else {
        out += v.dump();
    }
}

}  // namespace

std::string choicesText(const v1::SpecField& field) {
    std::string text;
    for (const auto& c : field.choices()) text += (text.empty() ? "" : "|") + c;
    return text;
}

std::string fieldComment(const v1::SpecField& field) {
    std::string c = field.has_range() ? field.range() : "";
    if (c.empty() && !field.unit().empty()) c = "[" + field.unit() + "]";
    if (field.choices_size() > 0) c += (c.empty() ? "" : "; ") + ("one of " + choicesText(field));
    return c;
}

std::string commentedSpec(const std::string& text,
                          const google::protobuf::RepeatedPtrField<v1::SpecField>& fields) {
    Table table;
    for (const auto& f : fields) table.emplace(f.path(), &f);
    std::string out;
    print(json::parse(text, nullptr, true, /*ignore_comments=*/true), "", 0, table, out);
    return out + "\n";
}

}  // namespace rhizo::cli
