#include "core/JsonView.h"

#include <cmath>

#include "core/Error.h"

namespace gantryplan {

JsonView::JsonView(const nlohmann::json& value, std::string file, std::string path)
    : value_(value), file_(std::move(file)), path_(std::move(path)) {}

void JsonView::fail(const std::string& what) const {
    throw InputError(file_ + ": " + (path_.empty() ? std::string("document") : "field '" + path_ + "'") + " " + what);
}

bool JsonView::has(const std::string& key) const { return value_.is_object() && value_.contains(key); }

JsonView JsonView::at(const std::string& key) const {
    if (!value_.is_object()) fail("must be an object");
    auto it = value_.find(key);
    const std::string child = path_.empty() ? key : path_ + "." + key;
    if (it == value_.end()) JsonView(value_, file_, child).fail("is missing");
    return JsonView(*it, file_, child);
}

JsonView JsonView::at(size_t index) const {
    if (!value_.is_array()) fail("must be an array");
    if (index >= value_.size()) fail("has no element " + std::to_string(index));
    return JsonView(value_[index], file_, path_ + "[" + std::to_string(index) + "]");
}

size_t JsonView::size() const {
    if (!value_.is_array()) fail("must be an array");
    return value_.size();
}

long long JsonView::integer() const {
    if (value_.is_number_integer()) return value_.get<long long>();
    if (value_.is_number_float()) {
        const double d = value_.get<double>();
        if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9e15) return static_cast<long long>(d);
    }
    fail("must be an integer");
}

double JsonView::number() const {
    if (!value_.is_number()) fail("must be a number");
    const double d = value_.get<double>();
    if (!std::isfinite(d)) fail("must be finite");
    return d;
}

std::string JsonView::string() const {
    if (!value_.is_string()) fail("must be a string");
    return value_.get<std::string>();
}

bool JsonView::boolean() const {
    if (!value_.is_boolean()) fail("must be true or false");
    return value_.get<bool>();
}

std::optional<double> JsonView::optionalNumber(const std::string& key) const {
    if (!has(key) || value_.at(key).is_null()) return std::nullopt;
    return at(key).number();
}

std::optional<std::string> JsonView::optionalString(const std::string& key) const {
    if (!has(key) || value_.at(key).is_null()) return std::nullopt;
    return at(key).string();
}

void JsonView::requireSchema(const std::string& expected, int supportedVersion) const {
    if (!value_.is_object()) fail("must be a JSON object");
    const std::string schema = string("schema");
    if (schema != expected) at("schema").fail("is '" + schema + "', expected '" + expected + "'");
    const long long version = integer("version");
    if (version < 1 || version > supportedVersion)
        at("version").fail("is " + std::to_string(version) + ", this build reads versions 1.." +
                           std::to_string(supportedVersion));
}

nlohmann::json parseJsonText(const std::string& text, const std::string& file) {
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw InputError(file + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
    }
}

}  // namespace gantryplan
