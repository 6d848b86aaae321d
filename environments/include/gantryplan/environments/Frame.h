#pragma once
// Plan view of the timber frames on a gantry's table, whatever their kind: the members as centre
// lines with a kind, the connection tasks (a point where two members are nailed, its demand and
// its connection type), the gantry workspace with its origin at the lower-left corner and the nail
// storage on its boundary. The paper's §4.1 floor frame, the wall panels and the multi-frame tables
// all produce this model (docs/generator.md). Metres and nails; z = 0 is the connection plane.
#include <array>
#include <string>
#include <vector>

#include "gantryplan/core/Error.h"
#include "gantryplan/highlevel/Instance.h"

namespace gantryplan {

enum class FrameKind {
    Floor,  // joists between two header joists (the paper's §4.1 frame, generalised)
    Wall,   // studs between plates, with door and window openings
    Multi,  // 2-4 floor or wall frames side by side on one table
};
std::string toString(FrameKind kind);
FrameKind parseFrameKind(const std::string& text);  // throws InputError

enum class MemberKind {
    HeaderJoist,  // floor: the two members the joist ends are nailed to (the paper's "header joists")
    Joist,
    Blocking,     // floor: short piece between neighbouring joists
    BottomPlate,  // wall
    TopPlate,
    CapPlate,  // wall: the second top plate when the top plate is doubled
    Stud,      // common stud, plate to plate
    KingStud,  // full-height stud beside an opening
    JackStud,  // carries the header, nailed to the king stud
    Header,    // lintel over an opening
    Sill,      // under a window
    Cripple,   // short stud above a header or below a sill
    Noggin,    // wall: short piece between neighbouring studs
};
std::string toString(MemberKind kind);

// What is nailed to what: each type has its own nail count (docs/generator.md has the table).
enum class ConnectionType {
    JoistToHeader,        // floor: joist end through the header joist (the paper's standard task)
    StrongJoistToHeader,  // floor: strengthened joint (corners and mid-span in the paper)
    BlockingToJoist,      // floor: a blocking end through its joist
    JoistPlies,           // floor: the two plies of a doubled joist face-nailed together
    StudToPlate,          // wall: stud end (common, king, jack or cripple) through a plate
    KingToHeader,         // wall: header end through the king stud
    JackToKing,           // wall: jack stud face-nailed to its king stud
    CrippleToHeader,      // wall: cripple foot on the header
    CrippleToSill,        // wall: sill nailed down into a cripple under it
    SillToJack,           // wall: sill end through the jack stud
    NogginToStud,         // wall: a noggin end through its stud
    CapToTopPlate,        // wall: doubled top plate face-nailed to the top plate
};
std::string toString(ConnectionType type);
std::vector<ConnectionType> allConnectionTypes();

struct FrameMember {
    MemberKind kind = MemberKind::Joist;
    Point3 start, end;  // centre line on the connection plane
    int frame = 0;      // which frame of the table (multi); 0 otherwise
};

struct FrameConnection {
    Point3 position;  // where the tool nails, z = 0
    ConnectionType type = ConnectionType::JoistToHeader;
    int demandNails = 0;
    std::array<int, 2> members{-1, -1};  // ids into Frame::members: the member nailed through, the other
    int frame = 0;
    bool strengthened() const { return type == ConnectionType::StrongJoistToHeader; }
};

// Plan bounding box of one frame and its kind. Stored as corner + size so the paper frame's
// extent keeps the exact values it was drawn with (no max - min round-off).
struct FrameBox {
    FrameKind kind = FrameKind::Floor;
    Point3 min;
    double width = 0.0;  // along x
    double depth = 0.0;  // along y
    double maxX() const { return min.x + width; }
    double maxY() const { return min.y + depth; }
};

// The space between two neighbouring parallel members that run along y (joists, full-height
// studs): where clamps stand in the cluttered workcells. `crossings` are the y of members across
// it (blocking, noggins, headers, sills), which a clamp keeps away from.
struct FrameBay {
    double x0 = 0, x1 = 0;  // centre lines of the two members
    double y0 = 0, y1 = 0;  // their ends (the header joists or the plates)
    std::vector<double> crossings;
};

struct Frame {
    FrameKind kind = FrameKind::Floor;
    std::string generator;         // provenance, written to the instance metadata
    double workspaceWidth = 0.0;   // along x
    double workspaceDepth = 0.0;   // along y
    std::vector<FrameBox> frames;  // one box per frame on the table
    std::vector<FrameMember> members;
    std::vector<FrameConnection> tasks;
    std::vector<FrameBay> bays;
    Point3 storage;  // depot
    int capacityNails = 0;

    FrameBox bounds() const;  // of every frame's box
    // Moves the frames, members, tasks and bays (not the workspace or the storage).
    void translate(double dx, double dy);
    // Appends `other`'s members, tasks, bays and boxes (member ids and frame numbers renumbered).
    void append(const Frame& other);
    int totalDemand() const;
    int count(ConnectionType type) const;
};

// The SDVRP instance of a frame: storage = depot, tasks in frame order, 2D Euclidean costs, the
// workspace, the frames' extent and the strengthened tasks in the metadata.
Instance frameToInstance(const Frame& frame, const std::string& name);

}  // namespace gantryplan
