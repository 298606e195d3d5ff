#include "client/cli/text_table.hpp"

#include <algorithm>

#include "client/cli/output.hpp"

namespace rhizo::cli {

namespace {

/// Code points in `s` (a continuation byte 10xxxxxx starts none).
std::size_t width(const std::string& s) {
    return static_cast<std::size_t>(std::count_if(
        s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

}  // namespace

std::string TextTable::aligned() const {
    std::vector<std::size_t> widths(header_.size(), 0);
    auto measure = [&](const std::vector<std::string>& row) {
        for (std::size_t k = 0; k < row.size() && k < widths.size(); ++k)
            widths[k] = std::max(widths[k], width(row[k]));
    };
    measure(header_);
    for (const auto& r : rows_) measure(r);
    std::string out;
    auto line = [&](const std::vector<std::string>& row) {
        std::string text;
        for (std::size_t k = 0; k < row.size() && k < widths.size(); ++k) {
            text += row[k];
            if (k + 1 < row.size()) text += std::string(widths[k] - width(row[k]) + 2, ' ');
        }
        while (!text.empty() && text.back() == ' ') text.pop_back();
        out += text + "\n";
    };
    line(header_);
    for (const auto& r : rows_) line(r);
    return out;
}

std::string TextTable::csv() const {
    std::string out;
    auto line = [&](const std::vector<std::string>& row) {
        for (std::size_t k = 0; k < row.size(); ++k) {
            if (k > 0) out += ',';
            out += csvField(row[k]);
        }
        out += "\n";
    };
    line(header_);
    for (const auto& r : rows_) line(r);
    return out;
}

}  // namespace rhizo::cli
