#include "gantryplan/core/JsonView.h"

#include <climits>
#include <cmath>
#include <cstdint>

#include "gantryplan/core/Error.h"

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
    if (value_.is_number_unsigned() && value_.get<std::uint64_t>() > static_cast<std::uint64_t>(LLONG_MAX))
        fail("is out of range (" + value_.dump() + ")");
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

namespace {
// Builds the document with nlohmann's DOM builder while keeping track of where in it the parser
// is, so that a bad token (a number that overflows a double, a syntax error) is reported with
// the field it belongs to, and refuses nesting deeper than any gantryplan schema needs.
class LocatingDomBuilder {
public:
    using Dom = nlohmann::detail::json_sax_dom_parser<nlohmann::json>;

    LocatingDomBuilder(nlohmann::json& root, const std::string& text, const std::string& file)
        : dom_(root), text_(text), file_(file) {}

    bool null() { return scalar(dom_.null()); }
    bool boolean(bool v) { return scalar(dom_.boolean(v)); }
    bool number_integer(nlohmann::json::number_integer_t v) { return scalar(dom_.number_integer(v)); }
    bool number_unsigned(nlohmann::json::number_unsigned_t v) { return scalar(dom_.number_unsigned(v)); }
    bool number_float(nlohmann::json::number_float_t v, const std::string& s) { return scalar(dom_.number_float(v, s)); }
    bool string(std::string& v) { return scalar(dom_.string(v)); }
    bool binary(nlohmann::json::binary_t& v) { return scalar(dom_.binary(v)); }
    bool start_object(std::size_t n) { return open(false) && dom_.start_object(n); }
    bool start_array(std::size_t n) { return open(true) && dom_.start_array(n); }
    bool key(std::string& k) {
        frames_.back().key = k;
        return dom_.key(k);
    }
    bool end_object() { return close() && dom_.end_object(); }
    bool end_array() { return close() && dom_.end_array(); }

    bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& e) {
        const std::string where = locationAt(position);
        if (e.id == 406) fail(where + ": a number too large for a double (at most about 1.8e308)");
        fail(where + ": not valid JSON");
    }

private:
    struct Frame {
        bool array = false;
        std::size_t elements = 0;  // array elements completed: the index of the one being read
        std::string key;           // object member being read
    };

    bool scalar(bool ok) {
        completed();
        return ok;
    }
    bool open(bool array) {
        if (frames_.size() >= kMaxJsonDepth)
            fail(locationAt(std::string::npos) + ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        frames_.push_back(Frame{array, 0, {}});
        return true;
    }
    bool close() {
        frames_.pop_back();
        completed();
        return true;
    }
    void completed() {
        if (!frames_.empty() && frames_.back().array) ++frames_.back().elements;
    }
    std::string fieldPath() const {
        std::string path;
        for (const Frame& f : frames_) {
            if (f.array) path += "[" + std::to_string(f.elements) + "]";
            else if (!f.key.empty()) path += (path.empty() ? "" : ".") + f.key;
        }
        return path;
    }
    // "line L, column C, field 'a.b[2]'" for a byte offset (npos: no position).
    std::string locationAt(std::size_t position) const {
        std::string out;
        if (position != std::string::npos) {
            const std::size_t end = std::min(position > 0 ? position - 1 : 0, text_.size());
            long line = 1, column = 1;
            for (std::size_t i = 0; i < end; ++i) {
                if (text_[i] == '\n') ++line, column = 1;
                else ++column;
            }
            out = "line " + std::to_string(line) + ", column " + std::to_string(column);
        }
        const std::string path = fieldPath();
        if (!path.empty()) out += (out.empty() ? "" : ", ") + std::string("field '") + path + "'";
        return out.empty() ? "document" : out;
    }
    [[noreturn]] void fail(const std::string& what) const { throw InputError(file_ + ": " + what); }

    Dom dom_;
    const std::string& text_;
    const std::string& file_;
    std::vector<Frame> frames_;
};
}  // namespace

nlohmann::json parseJsonText(const std::string& text, const std::string& file) {
    nlohmann::json document;
    LocatingDomBuilder builder(document, text, file);
    nlohmann::json::sax_parse(text, &builder);
    return document;
}

Point3 JsonView::point3() const {
    if (size() != 3) fail("must be [x, y, z]");
    return Point3{at(0).number(), at(1).number(), at(2).number()};
}

nlohmann::json point3Json(const Point3& p) { return nlohmann::json::array({p.x, p.y, p.z}); }

}  // namespace gantryplan
