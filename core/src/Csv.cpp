#include "gantryplan/core/Csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"

namespace gantryplan {

namespace {
// Splits one record starting at `at`; advances `at` past its line end and `line` by the lines it spans.
std::vector<std::string> nextRecord(const std::string& text, size_t& at, int& line, const std::string& file) {
    std::vector<std::string> cells(1);
    bool quoted = false, wasQuoted = false;
    const int startLine = line;
    while (at < text.size()) {
        const char c = text[at++];
        if (quoted) {
            if (c == '"') {
                if (at < text.size() && text[at] == '"') cells.back() += '"', ++at;
                else quoted = false;
            } else {
                if (c == '\n') ++line;
                cells.back() += c;
            }
            continue;
        }
        if (c == ',') {
            cells.emplace_back();
            wasQuoted = false;
        } else if (c == '"' && cells.back().empty() && !wasQuoted) {
            quoted = wasQuoted = true;
        } else if (c == '\n') {
            ++line;
            break;
        } else if (c == '\r' && at < text.size() && text[at] == '\n') {
            continue;
        } else {
            if (wasQuoted) throw InputError(file + ": line " + std::to_string(startLine) + ": text after a closing quote");
            cells.back() += c;
        }
    }
    if (quoted) throw InputError(file + ": line " + std::to_string(startLine) + ": unterminated quoted field");
    return cells;
}

bool blank(const std::vector<std::string>& cells) { return cells.size() == 1 && cells[0].empty(); }
}  // namespace

CsvTable CsvTable::parse(const std::string& text, const std::string& file) {
    CsvTable table;
    table.file_ = file;
    size_t at = 0;
    int line = 1;
    while (at < text.size() && table.header_.empty()) {
        auto cells = nextRecord(text, at, line, file);
        if (!blank(cells)) table.header_ = std::move(cells);
    }
    if (table.header_.empty()) throw InputError(file + ": empty CSV file (no header row)");
    while (at < text.size()) {
        const int recordLine = line;
        auto cells = nextRecord(text, at, line, file);
        if (blank(cells)) continue;
        if (cells.size() != table.header_.size())
            throw InputError(file + ": line " + std::to_string(recordLine) + " has " + std::to_string(cells.size()) +
                             " cells, the header has " + std::to_string(table.header_.size()));
        table.rows_.push_back(std::move(cells));
        table.lines_.push_back(recordLine);
    }
    return table;
}

CsvTable CsvTable::read(const std::filesystem::path& path) { return parse(readTextFile(path), path.string()); }

std::optional<size_t> CsvTable::column(const std::string& name) const {
    for (size_t c = 0; c < header_.size(); ++c)
        if (header_[c] == name) return c;
    return std::nullopt;
}

size_t CsvTable::requireColumn(const std::string& name) const {
    if (const auto c = column(name)) return *c;
    throw InputError(file_ + ": no column '" + name + "'");
}

double CsvTable::number(size_t r, size_t column) const {
    const std::string& text = rows_[r][column];
    const std::string where = file_ + ": line " + std::to_string(lines_[r]) + ", column '" + header_[column] + "'";
    if (text == "nan" || text == "NaN" || text == "-nan") return std::nan("");
    errno = 0;
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size()) throw InputError(where + ": '" + text + "' is not a number");
    if (errno == ERANGE && std::isinf(value)) throw InputError(where + ": '" + text + "' is out of range");
    return value;
}

}  // namespace gantryplan
