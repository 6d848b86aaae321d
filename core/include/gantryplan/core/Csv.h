#pragma once
// The one CSV reader: comma-separated, a header row, double-quoted fields with "" for a quote,
// empty fields kept (",," is an empty cell, never skipped), LF or CRLF line ends, blank lines
// ignored. Every row must have as many cells as the header. Errors name the file and line.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gantryplan {

class CsvTable {
public:
    static CsvTable parse(const std::string& text, const std::string& file);
    static CsvTable read(const std::filesystem::path& path);

    const std::vector<std::string>& header() const { return header_; }
    size_t rows() const { return rows_.size(); }
    const std::vector<std::string>& row(size_t r) const { return rows_[r]; }
    const std::string& cell(size_t r, size_t column) const { return rows_[r][column]; }
    // The column's index, or nullopt when the header has no such name.
    std::optional<size_t> column(const std::string& name) const;
    // The column's index; InputError naming the file when it is missing.
    size_t requireColumn(const std::string& name) const;
    // The cell as a number ("nan" and "inf" included); anything else, or a value that overflows a
    // double, is an InputError naming file, line and column.
    double number(size_t r, size_t column) const;
    int lineOf(size_t r) const { return lines_[r]; }
    const std::string& file() const { return file_; }

private:
    std::string file_;
    std::vector<std::string> header_;
    std::vector<std::vector<std::string>> rows_;
    std::vector<int> lines_;  // 1-based line of each row in the file
};

}  // namespace gantryplan
