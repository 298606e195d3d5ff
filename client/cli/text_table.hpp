#pragma once
/// A table of text cells printed aligned for a terminal or as CSV with one header row (the
/// `-o table|csv` of spec explain, table and compare). Thread-safety: a plain value.

#include <string>
#include <vector>

namespace rhizo::cli {

class TextTable {
  public:
    explicit TextTable(std::vector<std::string> header) : header_(std::move(header)) {}
    void add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
    std::size_t size() const noexcept { return rows_.size(); }
    /// Columns padded to their widest cell (by UTF-8 code points), two spaces apart.
    std::string aligned() const;
    /// The header and the rows as CSV.
    std::string csv() const;

  private:
    std::vector<std::string> header_;
    std::vector<std::vector<std::string>> rows_;
};

}  // namespace rhizo::cli
