#pragma once
// Read-only typed access to a JSON document that names the file and field path in every error,
// e.g. "frames.json: field 'tasks[3].demand_nails' must be an integer". Every artifact reader of
// the project goes through it so bad input always gives the same kind of message.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gantryplan/core/Point3.h"

namespace gantryplan {

class JsonView {
public:
    JsonView(const nlohmann::json& value, std::string file, std::string path = "");

    bool has(const std::string& key) const;
    JsonView at(const std::string& key) const;  // required member
    JsonView at(size_t index) const;            // array element
    size_t size() const;                        // array length (fails if not an array)

    long long integer() const;
    double number() const;  // finite
    std::string string() const;
    bool boolean() const;
    Point3 point3() const;  // [x, y, z]

    long long integer(const std::string& key) const { return at(key).integer(); }
    double number(const std::string& key) const { return at(key).number(); }
    std::string string(const std::string& key) const { return at(key).string(); }
    std::optional<double> optionalNumber(const std::string& key) const;
    std::optional<std::string> optionalString(const std::string& key) const;

    // Checks "schema" == expected and "version" <= supported.
    void requireSchema(const std::string& expected, int supportedVersion) const;

    [[noreturn]] void fail(const std::string& what) const;
    const nlohmann::json& raw() const { return value_; }
    const std::string& path() const { return path_; }

private:
    const nlohmann::json& value_;
    std::string file_;
    std::string path_;
};

// Parses text as JSON. A syntax error, a number that overflows a double or nesting deeper than
// kMaxJsonDepth is an InputError naming the file, line, column and the field being read.
inline constexpr std::size_t kMaxJsonDepth = 64;
nlohmann::json parseJsonText(const std::string& text, const std::string& file);

// [x, y, z]: how every artifact writes a point, the other side of JsonView::point3().
nlohmann::json point3Json(const Point3& p);

}  // namespace gantryplan
