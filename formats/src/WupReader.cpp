#include "gantryplan/formats/WupReader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "Millimetres.h"
#include "gantryplan/core/AtomicFile.h"
#include "gantryplan/core/Error.h"

namespace gantryplan {

namespace {

constexpr double kMetresPerMm = 0.001;
constexpr double kPi = 3.14159265358979323846;
constexpr int kCircleSegments = 32;  // an MP circle as a polygon
constexpr int kArcSegmentsPerHalfTurn = 16;

std::string upper(std::string s) {
    for (char& c : s)
        if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
    return s;
}

std::string trim(const std::string& s) {
    const size_t b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

void appendUtf8(std::string& out, unsigned code) {
    if (code < 0x80) {
        out += static_cast<char>(code);
    } else if (code < 0x800) {
        out += static_cast<char>(0xC0 | (code >> 6));
        out += static_cast<char>(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
        out += static_cast<char>(0xE0 | (code >> 12));
        out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
        out += static_cast<char>(0xF0 | (code >> 18));
        out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
        out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
        out += static_cast<char>(0x80 | (code & 0x3F));
    }
}

std::string decodeUtf16(const std::string& bytes, size_t start, bool littleEndian, const std::string& file) {
    if ((bytes.size() - start) % 2 != 0) throw InputError(file + ": UTF-16 text of an odd number of bytes (is the file cut short?)");
    std::string out;
    out.reserve((bytes.size() - start) / 2);
    auto unitAt = [&](size_t i) {
        const auto lo = static_cast<unsigned char>(bytes[i + (littleEndian ? 0 : 1)]);
        const auto hi = static_cast<unsigned char>(bytes[i + (littleEndian ? 1 : 0)]);
        return static_cast<unsigned>(hi) << 8 | lo;
    };
    for (size_t i = start; i < bytes.size(); i += 2) {
        unsigned code = unitAt(i);
        if (code >= 0xD800 && code < 0xE000) {
            const unsigned low = i + 3 < bytes.size() ? unitAt(i + 2) : 0;
            if (code >= 0xDC00 || low < 0xDC00 || low >= 0xE000)
                throw InputError(file + ": a lone UTF-16 surrogate at byte " + std::to_string(i) + " (not UTF-16 text?)");
            code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
            i += 2;
        }
        if (code == 0) throw InputError(file + ": a NUL character in UTF-16 text (not a WUP file?)");
        appendUtf8(out, code);
    }
    return out;
}

// Strict UTF-8 (no overlong forms, no surrogates, nothing above U+10FFFF): anything else is read
// as Latin-1, so every name reaches the outputs as valid UTF-8.
bool validUtf8(const std::string& s) {
    auto at = [&](size_t i) { return static_cast<unsigned char>(s[i]); };
    for (size_t i = 0; i < s.size();) {
        const unsigned c = at(i);
        if (c < 0x80) {
            ++i;
            continue;
        }
        int extra = 0;
        unsigned lo = 0x80, hi = 0xBF;  // the range of the byte after the lead
        if (c >= 0xC2 && c <= 0xDF) extra = 1;
        else if (c == 0xE0) extra = 2, lo = 0xA0;
        else if (c == 0xED) extra = 2, hi = 0x9F;
        else if (c >= 0xE1 && c <= 0xEF) extra = 2;
        else if (c == 0xF0) extra = 3, lo = 0x90;
        else if (c >= 0xF1 && c <= 0xF3) extra = 3;
        else if (c == 0xF4) extra = 3, hi = 0x8F;
        else return false;
        if (i + extra >= s.size()) return false;  // cut short
        if (at(i + 1) < lo || at(i + 1) > hi) return false;
        for (int k = 2; k <= extra; ++k)
            if ((at(i + k) >> 6) != 0x2) return false;
        i += extra + 1;
    }
    return true;
}

// One statement: "KEYWORD p1,p2,...;" and where it stands.
struct Statement {
    std::string keyword;
    std::string text;  // everything between the keyword and ';', trimmed
    std::vector<std::string> params;
    int line = 0;
};

// Keywords whose one parameter is free text (commas allowed: cadwork writes "29.0.358,2022-11-03").
const std::set<std::string> kFreeTextKeywords{"VERSION", "ANR", "ELB", "ELN", "ZNR", "REIHE", "WNP", "CAD", "CADRELEASE",
                                              "ELEMENTID", "CADDOKUMENTID", "BEARBEITER", "BAUVORHABEN", "KUNDENNAME",
                                              "OBJEKT", "ORT", "TXT", "MODELLREF", "CADMODELLREF", "TEILENR", "UNIT", "KN"};
// Processing gantryplan reads and counts but does not plan. Those marked open a polygon: the PP,
// KB, MP and TA points after them belong to them.
const std::set<std::string> kUnplanned{"PAF", "PSG", "PZF", "PML", "MPL", "SG", "KN", "BOY", "BOX", "BOZ", "FRZ", "FRY",
                                       "PFZ", "PFY", "KER", "REFKER", "NC", "UNIT", "ENDUNIT", "RBE", "RBE2", "ENDRBE2"};
const std::set<std::string> kUnplannedPolygons{"PAF", "PSG", "PZF", "PML"};
// References and identifiers of later versions: read, not needed.
const std::set<std::string> kReferences{"MODELLREF", "CADMODELLREF", "TEILENR", "ELEMENTID", "CADDOKUMENTID", "BEARBEITER",
                                        "BAUVORHABEN", "KUNDENNAME", "OBJEKT", "ORT", "ZNR", "REIHE", "WNP"};

class WupParser {
public:
    WupParser(std::string file, const WupReadOptions& options) : file_(std::move(file)), options_(options) {
        element_.file = file_;
    }

    Element run(const std::string& text) {
        size_t pos = 0;
        int lineNumber = 0;
        size_t statements = 0;
        // Where the last text ends: a statement cut short there is the file's end, not its middle.
        const size_t lastText = text.find_last_not_of(" \t\r\n");
        while (pos < text.size()) {
            // A line ends at LF, CR LF or a lone CR (old Mac line ends).
            size_t end = text.find_first_of("\r\n", pos);
            if (end == std::string::npos) end = text.size();
            ++lineNumber;
            if (end - pos > WupBounds::maxLineCharacters)
                throw InputError(where(lineNumber) + "line of " + std::to_string(end - pos) + " characters, at most " +
                                 std::to_string(WupBounds::maxLineCharacters));
            const std::string raw = text.substr(pos, end - pos);
            const bool last = lastText == std::string::npos || end > lastText;
            pos = end + (end + 1 < text.size() && text[end] == '\r' && text[end + 1] == '\n' ? 2 : 1);
            std::optional<Statement> s = split(raw, lineNumber, last);
            if (!s) continue;
            if (++statements > WupBounds::maxStatements)
                throw InputError(where(lineNumber) + "more than " + std::to_string(WupBounds::maxStatements) + " statements");
            handle(*s);
            if (s->keyword != "TXT") previous_ = s->keyword;  // a comment line between NR and its NBR keeps them together
        }
        finish(lineNumber);
        return std::move(element_);
    }

private:
    enum class Context { None, Member, Layer };

    std::string file_;
    WupReadOptions options_;
    Element element_;
    Context context_ = Context::None;
    LayerId layer_;
    int member_ = -1;
    Polygon* polygon_ = nullptr;  // where PP/KB/MP points go
    int zone_ = -1;               // the zone whose outline polygon_ is, or -1
    bool polygonReplacesRectangle_ = false;  // the first PP replaces a board's or part's rectangle
    Polygon ignoredPolygon_;                 // the points of processing that is only counted
    std::string polygonOwner_;
    std::vector<Point3> moduleOffsets_;
    std::vector<int> moduleLines_;
    std::vector<std::string> moduleNames_;
    int rbeDepth_ = 0;
    bool sawElm_ = false, sawVersion_ = false;
    std::string previous_;
    double nailsSoFar_ = 0;
    std::set<std::string> warnedOnce_;
    // What a board without its z stacks on, kept as the file is read (a pass over every board or
    // member for each board would make a file of many boards quadratic).
    std::map<LayerId, double> thickest_;  // by layer
    bool framed_ = false;
    double frameBottom_ = 0, frameTop_ = 0;

    std::string where(int line) const { return file_ + ":" + std::to_string(line) + ": "; }

    [[noreturn]] void failStatement(const Statement& s, const std::string& what) const {
        throw InputError(where(s.line) + s.keyword + ": " + what);
    }
    [[noreturn]] void failParameter(const Statement& s, size_t index, const char* name, const std::string& what) const {
        throw InputError(where(s.line) + s.keyword + ": parameter " + std::to_string(index + 1) + " (" + name + "): " + what);
    }
    void warnOnce(const std::string& kind, int line, const std::string& what) {
        if (warnedOnce_.insert(kind).second) element_.warnings.push_back(where(line) + what);
    }

    // "QS 2510,45,...;" after a ';': a second statement on the line, which WUP does not allow.
    static bool looksLikeStatement(const std::string& text) {
        size_t k = 0;
        while (k < text.size() && ((text[k] >= 'A' && text[k] <= 'Z') || (k > 0 && text[k] >= '0' && text[k] <= '9'))) ++k;
        return k >= 2 && k < text.size() && (text[k] == ' ' || text[k] == '\t' || text[k] == ';') && text.find(';', k) != std::string::npos;
    }

    std::optional<Statement> split(const std::string& raw, int line, bool lastLine) {
        std::string body = raw;
        const size_t semicolon = body.find(';');
        const bool terminated = semicolon != std::string::npos;
        if (terminated) {
            const std::string rest = trim(raw.substr(semicolon + 1));
            if (looksLikeStatement(rest))
                warnOnce("two-statements", line, "text after ';' ('" + rest.substr(0, 40) + "') is read as a comment: one statement a line");
            body.resize(semicolon);  // the rest is a comment
        }
        body = trim(body);
        if (body.empty()) return std::nullopt;
        Statement s;
        s.line = line;
        const size_t space = body.find_first_of(" \t");
        s.keyword = upper(body.substr(0, space));
        s.text = space == std::string::npos ? "" : trim(body.substr(space));
        if (!terminated && !kFreeTextKeywords.count(s.keyword))
            throw InputError(where(line) + s.keyword + ": no ';' ends the statement" +
                             (lastLine ? " (is the file cut short?)" : ""));
        if (!s.text.empty() && !kFreeTextKeywords.count(s.keyword)) {
            size_t from = 0;
            while (true) {
                const size_t comma = s.text.find(',', from);
                s.params.push_back(trim(s.text.substr(from, comma == std::string::npos ? std::string::npos : comma - from)));
                if (comma == std::string::npos) break;
                from = comma + 1;
            }
        }
        return s;
    }

    bool given(const Statement& s, size_t index) const { return index < s.params.size() && !s.params[index].empty(); }

    // A number as WUP writes it: digits with an optional '.', sign and (3.8) exponent; never nan,
    // inf or hex. `limit` bounds its magnitude.
    double number(const Statement& s, size_t index, const char* name, std::optional<double> fallback = std::nullopt,
                  double limit = WupBounds::maxCoordinateMm) const {
        if (!given(s, index)) {
            if (fallback) return *fallback;
            failParameter(s, index, name, index < s.params.size() ? "is empty" : "is missing");
        }
        const std::string& t = s.params[index];
        bool digit = false, ok = true;
        for (size_t i = 0; i < t.size() && ok; ++i) {
            const char c = t[i];
            if (c >= '0' && c <= '9') digit = true;
            else ok = c == '.' || c == '+' || c == '-' || c == 'e' || c == 'E';
        }
        double value = 0;
        const bool plus = t[0] == '+';
        if (plus && t.size() > 1 && (t[1] == '-' || t[1] == '+')) failParameter(s, index, name, "'" + t + "' is not a number");
        const char* begin = t.data() + (plus ? 1 : 0);
        const auto [ptr, ec] = std::from_chars(begin, t.data() + t.size(), value);
        if (!ok || !digit || ec != std::errc() || ptr != t.data() + t.size() || !std::isfinite(value))
            failParameter(s, index, name, "'" + t + "' is not a number");
        if (std::abs(value) > limit) failParameter(s, index, name, t + " is beyond +-" + millimetres(limit * kMetresPerMm));
        return value;
    }
    double length(const Statement& s, size_t index, const char* name, std::optional<double> fallback = std::nullopt) const {
        return number(s, index, name, fallback) * kMetresPerMm;
    }
    int code(const Statement& s, size_t index, const char* name, std::optional<double> fallback = 0) const {
        const double v = number(s, index, name, fallback, 1e9);
        if (v != std::floor(v)) failParameter(s, index, name, s.params[index] + " is not a whole number");
        return static_cast<int>(v);
    }
    std::string text(const Statement& s, size_t index) const { return index < s.params.size() ? s.params[index] : ""; }

    Point3 offset() const { return moduleOffsets_.empty() ? Point3{} : moduleOffsets_.back(); }
    Point3 at(double x, double y, double z = 0) const {
        const Point3 o = offset();
        return {x + o.x, y + o.y, z + o.z};
    }
    // Outlines made here are closed as a file's are: the first point repeated last.
    Polygon rectangle(double x, double y, double lx, double ly) const {
        return {at(x, y), at(x + lx, y), at(x + lx, y + ly), at(x, y + ly), at(x, y)};
    }
    void requireSize(const Statement& s, size_t index, const char* name, double v) const {
        if (v < 0) failParameter(s, index, name, "must not be negative");
    }

    void openPolygon(Polygon* target, const std::string& owner, bool replacesRectangle) {
        polygon_ = target, polygonOwner_ = owner, polygonReplacesRectangle_ = replacesRectangle;
        zone_ = -1;
    }

    // A zone's control code is its first point's (PP's i, MP's i): what a PSF blocks.
    void takeZoneCode(const Statement& s, size_t index) {
        if (zone_ < 0 || !element_.zones[static_cast<size_t>(zone_)].outline.empty()) return;
        element_.zones[static_cast<size_t>(zone_)].code = code(s, index, "i, control code");
    }

    void handle(const Statement& s) {
        const std::string& k = s.keyword;
        if (k == "TXT" || kReferences.count(k)) return;
        if (k == "VERSION") {
            element_.version = s.text, sawVersion_ = true;
            return;
        }
        if (k == "ANR") return void(element_.order = s.text);
        if (k == "ELB") return void(element_.type = s.text);
        if (k == "ELN") return void(element_.name = s.text);
        if (k == "CAD" || k == "CADRELEASE") return void(element_.cad += (element_.cad.empty() ? "" : " ") + s.text);
        if (k == "ELA") return readView(s);
        if (k == "ELM") return readSize(s);
        if (k == "MODUL") return openModule(s);
        if (k == "ENDMODUL") return closeModule(s);
        if (k == "UG" || k == "OG" || k == "LS" || k == "QS" || k == "EBT") return readMember(s);
        if (k == "BT4" || k == "BT6") return readCornerPart(s);
        if (k == "BTN" || k == "RT") return readOutlinedPart(s);
        if (k == "PROPERTY") return readProperty(s);
        if (std::optional<LayerId> id = layerKeyword(k)) return readBoard(s, *id);
        if (k == "PP") return readPoint(s);
        if (k == "KB") return readArc(s);
        if (k == "MP") return readCircle(s);
        if (k == "TA") return count(s);
        if (k == "NR") return readNailLine(s);
        if (k == "NBR") return readPattern(s);
        if (k == "PSZ" || k == "PSF") return readZone(s);
        if (k == "SZ") return readPlateZone(s);
        if (k == "RBE2" || k == "RBE") ++rbeDepth_;
        if (k == "ENDRBE2" && rbeDepth_ > 0) --rbeDepth_;
        if (kUnplanned.count(k) || isShuttering(k)) {
            count(s);
            openPolygon(kUnplannedPolygons.count(k) || isShuttering(k) ? &ignoredPolygon_ : nullptr, k, false);
            ignoredPolygon_.clear();
            return;
        }
        KeywordCount& c = element_.unknown[k];
        if (c.count++ == 0) c.firstLine = s.line;
        openPolygon(&ignoredPolygon_, k, false);  // points after an unknown keyword are its own
        ignoredPolygon_.clear();
    }

    void count(const Statement& s) {
        KeywordCount& c = element_.unplanned[s.keyword];
        if (c.count++ == 0) c.firstLine = s.line;
    }

    static bool isShuttering(const std::string& k) {
        return (k.rfind("SLI", 0) == 0 || k.rfind("SLA", 0) == 0) && k.size() > 3 &&
               std::all_of(k.begin() + 3, k.end(), [](char c) { return c >= '0' && c <= '9'; });
    }

    static std::optional<LayerId> layerKeyword(const std::string& k) {
        if (k.size() < 4 || k.size() > 5 || k.compare(0, 2, "PL") != 0 || (k[2] != 'I' && k[2] != 'A')) return std::nullopt;
        if (k.size() == 5 && k[3] == '0') return std::nullopt;  // PLI01 is no layer of WUP's
        int n = 0;
        for (size_t i = 3; i < k.size(); ++i) {
            if (k[i] < '0' || k[i] > '9') return std::nullopt;
            n = n * 10 + (k[i] - '0');
        }
        if (n > 10) return std::nullopt;
        return LayerId{k[2] == 'I' ? ElementSide::Inside : ElementSide::Outside, n};
    }

    void readView(const Statement& s) {
        const std::string v = upper(text(s, 0));
        if (v.empty()) return;  // the specification's default, INNEN
        if (v == "INNEN" || v == "INTERIOR" || v == "INTERNAL" || v == "INSIDE") element_.viewedFrom = ElementSide::Inside;
        else if (v == "AUSSEN" || v == "EXTERIOR" || v == "EXTERNAL" || v == "OUTSIDE") element_.viewedFrom = ElementSide::Outside;
        else failParameter(s, 0, "view", "'" + text(s, 0) + "' is not INNEN, AUSSEN, INTERIOR, EXTERIOR, INTERNAL or EXTERNAL");
    }

    void readSize(const Statement& s) {
        element_.length = length(s, 0, "lx");
        element_.width = length(s, 1, "by");
        element_.thickness = length(s, 2, "hz");
        requireSize(s, 0, "lx", element_.length), requireSize(s, 1, "by", element_.width), requireSize(s, 2, "hz", element_.thickness);
        const int n = code(s, 3, "n, quantity", 1);
        if (n < 1) failParameter(s, 3, "n, quantity", "must be at least 1");
        element_.quantity = n;
        sawElm_ = true;
    }

    void openModule(const Statement& s) {
        if (static_cast<int>(moduleOffsets_.size()) >= WupBounds::maxModuleDepth)
            failStatement(s, "modules nested deeper than " + std::to_string(WupBounds::maxModuleDepth));
        for (size_t i = 0; i < 3; ++i) requireSize(s, i, i == 0 ? "lx" : i == 1 ? "by" : "hz", number(s, i, i == 0 ? "lx" : i == 1 ? "by" : "hz"));
        const Point3 origin = at(length(s, 3, "x"), length(s, 4, "y"), length(s, 6, "z", 0));
        moduleOffsets_.push_back(origin);
        moduleLines_.push_back(s.line);
        moduleNames_.push_back(text(s, 5));
        context_ = Context::None, polygon_ = nullptr;
    }

    void closeModule(const Statement& s) {
        if (moduleOffsets_.empty()) failStatement(s, "no MODUL is open");
        moduleOffsets_.pop_back(), moduleLines_.pop_back(), moduleNames_.pop_back();
        context_ = Context::None, polygon_ = nullptr;
    }

    ElementMember& addMember(const Statement& s, ElementMemberKind kind, Polygon outline, double zMin, double height,
                             int material, std::string name) {
        ElementMember m;
        m.kind = kind, m.keyword = s.keyword, m.name = std::move(name), m.material = material, m.outline = std::move(outline);
        m.zMin = zMin + offset().z, m.zMax = m.zMin + height;
        m.module = moduleNames_.empty() ? "" : moduleNames_.back();
        m.line = s.line;
        if (isFrameMember(m)) {
            frameBottom_ = framed_ ? std::min(frameBottom_, m.zMin) : m.zMin;
            frameTop_ = framed_ ? std::max(frameTop_, m.zMax) : m.zMax;
            framed_ = true;
        }
        element_.members.push_back(std::move(m));
        member_ = static_cast<int>(element_.members.size()) - 1;
        context_ = Context::Member, polygon_ = nullptr;
        return element_.members.back();
    }

    // UG, OG, LS, EBT: lx,by,hz,x,y,i,name,z; QS: ly,bx,hz,x,y,i,name,z (its length along y).
    void readMember(const Statement& s) {
        const bool stud = s.keyword == "QS";
        const double a = length(s, 0, stud ? "ly" : "lx"), b = length(s, 1, stud ? "bx" : "by"), h = length(s, 2, "hz");
        requireSize(s, 0, stud ? "ly" : "lx", a), requireSize(s, 1, stud ? "bx" : "by", b), requireSize(s, 2, "hz", h);
        const double x = length(s, 3, "x"), y = length(s, 4, "y");
        const ElementMemberKind kind = s.keyword == "UG" ? ElementMemberKind::BottomPlate
                                       : s.keyword == "OG" ? ElementMemberKind::TopPlate
                                       : s.keyword == "LS" ? ElementMemberKind::Longitudinal
                                       : stud              ? ElementMemberKind::Stud
                                                           : ElementMemberKind::BuiltIn;
        addMember(s, kind, stud ? rectangle(x, y, b, a) : rectangle(x, y, a, b), length(s, 7, "z", 0), h, code(s, 5, "i, material"),
                  text(s, 6));
    }

    // BT4: lx,by,hz, 4 corners, i,name,z; BT6: lx,by,hz, 6 corners, i,name,z. The corners P1.1..P1.n
    // and P2.1..P2.n are the member's two ends; its outline runs through them in that order.
    void readCornerPart(const Statement& s) {
        const int perEnd = s.keyword == "BT4" ? 2 : 3;
        const double h = length(s, 2, "hz");
        requireSize(s, 2, "hz", h);
        static const char* names[] = {"x1.1", "y1.1", "x1.2", "y1.2", "x1.3", "y1.3", "x2.1", "y2.1", "x2.2", "y2.2", "x2.3", "y2.3"};
        std::vector<Point3> ends[2];
        for (int e = 0; e < 2; ++e)
            for (int p = 0; p < perEnd; ++p) {
                const size_t i = 3 + 2 * (e * perEnd + p);
                const int name = 2 * (e * 3 + p);
                ends[e].push_back(at(length(s, i, names[name]), length(s, i + 1, names[name + 1])));
            }
        Polygon outline = ends[0];
        outline.insert(outline.end(), ends[1].begin(), ends[1].end());  // the specification's loop: P1.1..P1.n, P2.1..P2.n
        outline.push_back(outline.front());
        const size_t rest = 3 + 4 * perEnd;
        addMember(s, ElementMemberKind::Part, outline, length(s, rest + 2, "z", 0), h, code(s, rest, "i, material"), text(s, rest + 1));
    }

    // BTn, RT: lx,by,hz,x,y,z,i,name, an outline (PP/KB) following; without one, the rectangle.
    void readOutlinedPart(const Statement& s) {
        const double a = length(s, 0, "lx"), b = length(s, 1, "by"), h = length(s, 2, "hz");
        requireSize(s, 0, "lx", a), requireSize(s, 1, "by", b), requireSize(s, 2, "hz", h);
        const double x = length(s, 3, "x"), y = length(s, 4, "y");
        ElementMember& m = addMember(s, s.keyword == "RT" ? ElementMemberKind::Unprocessed : ElementMemberKind::Part,
                                     rectangle(x, y, a, b), length(s, 5, "z", 0), h, code(s, 6, "i, material"), text(s, 7));
        openPolygon(&m.outline, s.keyword, true);
    }

    void readProperty(const Statement& s) {
        if (context_ != Context::Member) return count(s);
        if (!given(s, 0)) failParameter(s, 0, "n, name", "is missing");
        std::string value = text(s, 1);
        for (size_t i = 2; i < s.params.size(); ++i) value += "," + s.params[i];
        if (value.size() >= 2 && value.front() == '"' && value.back() == '"') value = value.substr(1, value.size() - 2);
        element_.members[member_].properties[s.params[0]] = value;
    }


    // PLIn / PLAn: lx,by,hz,x,y,i,name[,z]; z, when missing, stacks the layer on the ones below.
    void readBoard(const Statement& s, const LayerId& id) {
        const double a = length(s, 0, "lx"), b = length(s, 1, "by"), t = length(s, 2, "hz, thickness");
        requireSize(s, 0, "lx", a), requireSize(s, 1, "by", b), requireSize(s, 2, "hz, thickness", t);
        ElementBoard board;
        board.layer = id;
        board.thickness = t;
        board.material = code(s, 5, "i, material");
        board.name = text(s, 6);
        board.outline = rectangle(length(s, 3, "x"), length(s, 4, "y"), a, b);
        if (given(s, 7)) {
            board.z = length(s, 7, "z") + offset().z;
        } else if (id.number == 0) {
            board.z = offset().z;
        } else {
            double stacked = 0;
            for (int n = 1; n < id.number; ++n)
                if (const auto it = thickest_.find({id.side, n}); it != thickest_.end()) stacked += it->second;
            board.z = id.side == ElementSide::Inside ? frameTop_ + stacked : frameBottom_ - stacked - t;
        }
        thickest_[id] = std::max(thickest_[id], t);
        board.line = s.line;
        element_.boards.push_back(std::move(board));
        context_ = Context::Layer, layer_ = id, member_ = -1;
        openPolygon(&element_.boards.back().outline, s.keyword, true);
    }

    void addPolygonPoint(const Statement& s, const Point3& p) {
        if (polygonReplacesRectangle_) polygon_->clear(), polygonReplacesRectangle_ = false;
        if (polygon_->size() >= WupBounds::maxPolygonPoints)
            failStatement(s, "polygon of " + polygonOwner_ + " has more than " + std::to_string(WupBounds::maxPolygonPoints) + " points");
        polygon_->push_back(p);
    }

    void requirePolygon(const Statement& s) const {
        if (!polygon_) failStatement(s, "no polygon is open here (PP, KB and MP follow PLI/PLA, BTn, PSZ, PSF, PAF, ...)");
    }

    // PP x,y,t,i,alpha,z: the next point of the open polygon (in a board's outline x, y suffice).
    void readPoint(const Statement& s) {
        requirePolygon(s);
        const double x = length(s, 0, "x"), y = length(s, 1, "y");
        for (size_t i = 2; i < std::min<size_t>(s.params.size(), 6); ++i) number(s, i, "t, i, alpha, z", 0.0);
        takeZoneCode(s, 3);
        addPolygonPoint(s, at(x, y));
    }

    // KB x,y,r,type,...: an arc from the polygon's last point to (x, y) of radius r; type Acw / Acc
    // (at most half a turn) or ACW / ACC (more), clockwise or counter-clockwise.
    void readArc(const Statement& s) {
        requirePolygon(s);
        if (polygon_->empty() || polygonReplacesRectangle_) failStatement(s, "an arc needs a PP point before it");
        const Point3 to = at(length(s, 0, "x"), length(s, 1, "y"));
        const double r = std::abs(length(s, 2, "r, radius"));
        const std::string type = text(s, 3);
        if (type != "Acw" && type != "Acc" && type != "ACW" && type != "ACC")
            failParameter(s, 3, "type", "'" + type + "' is not Acw, Acc, ACW or ACC");
        const bool clockwise = type == "Acw" || type == "ACW", large = type == "ACW" || type == "ACC";
        for (size_t i = 4; i < std::min<size_t>(s.params.size(), 8); ++i) number(s, i, "t, i, alpha, z", 0.0);
        const Point3 from = polygon_->back();
        const double dx = to.x - from.x, dy = to.y - from.y, chord = std::hypot(dx, dy);
        if (chord == 0) return;
        // Exports round points and radii to the mm: a radius up to 1 mm short of half the chord is a half turn.
        if (r < chord / 2 - 1e-3) failParameter(s, 2, "r, radius", "is shorter than half the chord, " + millimetres(chord / 2) + " mm");
        const double h = std::sqrt(std::max(0.0, r * r - chord * chord / 4));
        // The centre lies left of the chord for a counter-clockwise arc of at most half a turn.
        const double side = (clockwise == large) ? 1 : -1;
        const Point3 centre{(from.x + to.x) / 2 - side * h * dy / chord, (from.y + to.y) / 2 + side * h * dx / chord, 0};
        double a0 = std::atan2(from.y - centre.y, from.x - centre.x), a1 = std::atan2(to.y - centre.y, to.x - centre.x);
        double sweep = a1 - a0;
        if (clockwise) {
            while (sweep > 0) sweep -= 2 * kPi;
        } else {
            while (sweep < 0) sweep += 2 * kPi;
        }
        const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(sweep) / kPi * kArcSegmentsPerHalfTurn)));
        for (int k = 1; k < steps; ++k) {
            const double a = a0 + sweep * k / steps;
            addPolygonPoint(s, {centre.x + r * std::cos(a), centre.y + r * std::sin(a), to.z});
        }
        addPolygonPoint(s, to);
    }

    // MP xm,ym,r,t,i,zm: a whole circle round (xm, ym).
    void readCircle(const Statement& s) {
        requirePolygon(s);
        const double x = length(s, 0, "xm"), y = length(s, 1, "ym"), r = std::abs(length(s, 2, "r, radius"));
        for (size_t i = 3; i < std::min<size_t>(s.params.size(), 6); ++i) number(s, i, "t, i, zm", 0.0);
        if (r == 0) failParameter(s, 2, "r, radius", "must not be 0");
        polygon_->clear(), polygonReplacesRectangle_ = false;
        takeZoneCode(s, 4);
        const Point3 c = at(x, y);
        for (int k = 0; k <= kCircleSegments; ++k) {
            const double a = 2 * kPi * (k % kCircleSegments) / kCircleSegments;
            polygon_->push_back({c.x + r * std::cos(a), c.y + r * std::sin(a), 0});
        }
    }

    LayerId nailingLayer(const Statement& s) {
        if (context_ == Context::Layer) return layer_;
        warnOnce("nails-outside-layer", s.line, s.keyword + " outside a board layer (no PLI/PLA before it): nailed on the frame, layer PLI0");
        return LayerId{ElementSide::Inside, 0};
    }

    void addNails(const Statement& s, double nails) {
        nailsSoFar_ += nails;
        if (nailsSoFar_ > static_cast<double>(WupBounds::maxNails))
            failStatement(s, "the file's nail lines hold more than " + std::to_string(WupBounds::maxNails) + " nails");
    }

    // NR xa,ya,xe,ye,a,i[,rx,ry,rz]: nails from the first point to the last at spacing a.
    void readNailLine(const Statement& s) {
        NailLine l;
        l.layer = nailingLayer(s);
        l.first = at(length(s, 0, "xa"), length(s, 1, "ya"));
        l.last = at(length(s, 2, "xe"), length(s, 3, "ye"));
        l.spacing = length(s, 4, "a, spacing");
        l.unit = code(s, 5, "i, unit", std::nullopt);
        const double len = l.length();
        if (l.spacing < 0) failParameter(s, 4, "a, spacing", "must not be negative");
        if (len > 0 && l.spacing == 0)
            failParameter(s, 4, "a, spacing", "is 0 on a line of " + millimetres(len) + " mm (a single nail has its first and last point equal)");
        if (len > 0 && l.spacing < WupBounds::minSpacingMm * kMetresPerMm)
            failParameter(s, 4, "a, spacing", "is under " + millimetres(WupBounds::minSpacingMm * kMetresPerMm) + " mm");
        if (len == 0) l.spacing = 0;
        bool tilted = false;
        for (size_t i = 6; i < std::min<size_t>(s.params.size(), 9); ++i) tilted |= number(s, i, "rx, ry, rz", 0.0, 360) != 0;
        if (tilted) warnOnce("tilted", s.line, "NR: tilted nails (rx, ry, rz) are planned as upright");
        if (rbeDepth_ > 0) warnOnce("rbe", s.line, "NR in a processing plane (RBE2): planned in the element plane");
        addNails(s, nailCount(len, l.spacing, options_.nailSpacing));
        l.line = s.line;
        element_.nailLines.push_back(std::move(l));
        polygon_ = nullptr;
    }

    // NBR x,y,i: one more nail beside every nail of the NR before it.
    void readPattern(const Statement& s) {
        if (element_.nailLines.empty() || (previous_ != "NR" && previous_ != "NBR"))
            failStatement(s, "must follow an NR (a pattern of the nail line before it)");
        NailLine& l = element_.nailLines.back();
        l.pattern.push_back({length(s, 0, "x"), length(s, 1, "y"), code(s, 2, "i, unit", std::nullopt)});
        addNails(s, nailCount(l.length(), l.spacing, options_.nailSpacing));
    }

    void readZone(const Statement& s) {
        ElementZone z;
        z.kind = s.keyword == "PSZ" ? ZoneKind::Protection : ZoneKind::BlockedSurface;
        if (context_ == Context::Layer) z.layer = layer_;
        else z.onLayer = false, z.member = context_ == Context::Member ? member_ : -1;
        z.line = s.line;
        element_.zones.push_back(std::move(z));
        openPolygon(&element_.zones.back().outline, s.keyword, false);
        zone_ = static_cast<int>(element_.zones.size()) - 1;
    }

    // SZ x,l: a stretch of the plate before it, from x along its length for l.
    void readPlateZone(const Statement& s) {
        if (context_ != Context::Member) failStatement(s, "must follow the plate or member it blocks");
        const double x = length(s, 0, "x") + offset().x, l = length(s, 1, "l, length");
        if (l < 0) failParameter(s, 1, "l, length", "must not be negative");
        const PlanBox box = boundsOf(element_.members[member_].outline);
        const bool alongY = element_.members[member_].kind == ElementMemberKind::Stud;
        ElementZone z;
        z.kind = ZoneKind::BlockedPlate, z.onLayer = false, z.member = member_, z.line = s.line;
        if (alongY) {
            const double y = x - offset().x + offset().y;
            z.outline = {{box.minX, y, 0}, {box.maxX, y, 0}, {box.maxX, y + l, 0}, {box.minX, y + l, 0}};
        } else {
            z.outline = {{x, box.minY, 0}, {x + l, box.minY, 0}, {x + l, box.maxY, 0}, {x, box.maxY, 0}};
        }
        z.outline.push_back(z.outline.front());  // closed, as the reader's own outlines are
        element_.zones.push_back(std::move(z));
        polygon_ = nullptr;
    }

    // A polygon's closing point repeats its first; one that does not is closed with a warning.
    void checkPolygon(Polygon& p, const std::string& what, int line, bool mayBeEmpty) {
        if (p.size() >= 2 && std::abs(p.front().x - p.back().x) < 1e-9 && std::abs(p.front().y - p.back().y) < 1e-9) {
            p.pop_back();
        } else if (p.size() >= 3) {
            warnOnce("open-polygon", line, what + ": outline not closed (its last point is not its first): closed from the last point to the first");
        }
        if (p.empty() && mayBeEmpty) return;
        if (p.size() < 3 || polygonArea(p) <= 0)
            throw InputError(where(line) + what + ": outline of " + std::to_string(p.size()) + " points encloses no area");
    }

    void finish(int lastLine) {
        if (!moduleLines_.empty())
            throw InputError(where(moduleLines_.back()) + "MODUL: not closed by ENDMODUL before the end of the file (is it cut short?)");
        if (!sawVersion_) warnOnce("version", 1, "no VERSION statement: read as WUP 3.4");
        for (ElementMember& m : element_.members) checkPolygon(m.outline, m.keyword, m.line, false);
        for (ElementBoard& b : element_.boards) checkPolygon(b.outline, b.layer.name(), b.line, false);
        for (ElementZone& z : element_.zones) checkPolygon(z.outline, z.kind == ZoneKind::Protection ? "PSZ" : z.kind == ZoneKind::BlockedSurface ? "PSF" : "SZ", z.line, false);
        if (!sawElm_) {
            const PlanBox box = element_.extent();
            element_.length = std::max(0.0, box.maxX), element_.width = std::max(0.0, box.maxY);
            element_.thickness = element_.frameTop() - element_.frameBottom();
            warnOnce("elm", std::max(1, lastLine), "no ELM statement: the element's size is taken from its parts");
        }
        const PlanBox extent = element_.extent();
        constexpr double tolerance = 1e-3;  // a nail up to 1 mm outside the element's parts (the mm rounding of the export)
        std::map<LayerId, double> faces;  // one pass over the boards a layer, not one a line
        for (NailLine& l : element_.nailLines) {
            auto known = faces.find(l.layer);
            if (known == faces.end()) known = faces.emplace(l.layer, element_.nailingFace(l.layer)).first;
            const double face = known->second;
            l.first.z = l.last.z = face;
            for (const Point3& p : nailPositions(l.first, l.last, l.spacing, options_.nailSpacing)) {
                l.nails.push_back({p, l.unit});
                for (const NailPatternPoint& q : l.pattern) l.nails.push_back({{p.x + q.dx, p.y + q.dy, face}, q.unit});
            }
            for (const Nail& n : l.nails)
                if (n.position.x < extent.minX - tolerance || n.position.x > extent.maxX + tolerance ||
                    n.position.y < extent.minY - tolerance || n.position.y > extent.maxY + tolerance)
                    throw InputError(where(l.line) + "NR: nail at (" + millimetres(n.position.x) + ", " + millimetres(n.position.y) +
                                     ") mm lies outside the element (" + millimetres(extent.minX) + ".." + millimetres(extent.maxX) + " x " +
                                     millimetres(extent.minY) + ".." + millimetres(extent.maxY) + " mm)");
        }
        for (const auto& [keyword, c] : element_.unknown)
            element_.warnings.push_back(where(c.firstLine) + "unknown keyword '" + keyword + "' (" + std::to_string(c.count) +
                                        (c.count == 1 ? " statement" : " statements") + "), not read");
    }
};

}  // namespace

std::string decodeWupText(const std::string& bytes, const std::string& file) {
    auto starts = [&](const char* bom, size_t n) { return bytes.size() >= n && bytes.compare(0, n, bom, n) == 0; };
    if (starts("\xFF\xFE", 2)) return decodeUtf16(bytes, 2, true, file);
    if (starts("\xFE\xFF", 2)) return decodeUtf16(bytes, 2, false, file);
    // UTF-16LE without a BOM: its first character (a keyword's letter) has a zero high byte.
    if (bytes.size() >= 2 && bytes[0] != 0 && bytes[1] == 0) return decodeUtf16(bytes, 0, true, file);
    if (bytes.size() >= 2 && bytes[0] == 0 && bytes[1] != 0) return decodeUtf16(bytes, 0, false, file);
    const std::string text = starts("\xEF\xBB\xBF", 3) ? bytes.substr(3) : bytes;
    if (text.find('\0') != std::string::npos) throw InputError(file + ": a NUL byte in the text (not a WUP file?)");
    if (validUtf8(text)) return text;
    std::string out;  // Latin-1, as cadwork writes it
    out.reserve(text.size() + text.size() / 8);
    for (const char c : text) appendUtf8(out, static_cast<unsigned char>(c));
    return out;
}

Element parseWup(const std::string& bytes, const std::string& file, const WupReadOptions& options) {
    if (bytes.size() > WupBounds::maxFileBytes)
        throw InputError(file + ": " + std::to_string(bytes.size()) + " bytes, a WUP file is at most " +
                         std::to_string(WupBounds::maxFileBytes) + " bytes");
    return WupParser(file, options).run(decodeWupText(bytes, file));
}

Element readWupFile(const std::filesystem::path& path, const WupReadOptions& options) {
    return parseWup(readTextFile(path, WupBounds::maxFileBytes), path.string(), options);
}

}  // namespace gantryplan
