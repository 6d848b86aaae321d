#pragma once
// Wall panels framed flat on the table, deterministic by (seed, index): bottom and top plates
// along x, studs along y at a spacing on centre, door and window openings (king and jack studs,
// header, sill, cripples above the header and below the sill), optional noggin rows and a doubled
// top plate; one connection task at every junction, its demand by connection type
// (docs/generator.md: the rules and the nailing schedule they follow).
#include <cstdint>
#include <string>
#include <vector>

#include "gantryplan/core/Error.h"
#include "gantryplan/core/Random.h"
#include "gantryplan/environments/Frame.h"
#include "gantryplan/environments/WorkspaceLayout.h"
#include "gantryplan/highlevel/Instance.h"

namespace gantryplan {

// Nails per connection, by type (docs/generator.md gives the practice behind each).
struct WallNailing {
    int studToPlate = 2;                   // end nails through the plate into a stud end
    int kingToHeader = 4;                  // end nails through the king stud into a header end
    int jackToKing = 6;                    // face nails, in pairs along a door-height jack
    int crippleToHeader = 2;               // cripple foot on the header
    int crippleToSill = 2;                 // down through the sill into a cripple
    int sillToJack = 3;                    // end nails through the jack into a sill end
    int nogginToStud = 2;                  // end nails through the stud into a noggin end
    int capToTopPlate = 2;                 // face nails, doubled top plate into the top plate, per point
    int nails(ConnectionType type) const;  // 0 for the floor types
};

struct WallFrameRules {
    double lengthMin = 3.0, lengthMax = 6.0;  // m along the plates
    double heightMin = 2.4, heightMax = 3.0;  // m, plates included
    double studSpacing = 0.6;                 // m on centre, measured from the left end
    double memberThickness = 0.045;           // m: every member's width in plan
    bool doubledTopPlate = false;
    int openings = 1;                                   // per panel, 0..12
    double doorShare = 0.3;                             // probability that an opening is a door
    double windowWidthMin = 0.6, windowWidthMax = 1.2;  // m, rough opening
    double doorWidthMin = 0.8, doorWidthMax = 1.0;
    double headHeight = 2.1;                          // m, header underside above the panel's bottom edge
    double sillHeightMin = 0.8, sillHeightMax = 1.1;  // m, top of the sill
    double headerDepth = 0.195, deepHeaderDepth = 0.245, deepHeaderSpan = 1.2;  // m: deeper over wider openings
    double minCrippleLength = 0.1;    // m: a shorter gap above a header is packed out, no cripples
    int minStudsBetweenOpenings = 1;  // common studs between neighbouring openings (and the panel's ends)
    int nogginRows = 0;               // rows at equal intervals up the studs, 0..4
    double capNailSpacing = 0.6;      // m, most between cap-plate nailing points
    WallNailing nails;
    WorkspaceRules workspace;
    int capacityNails = 100;

    void validate() const;  // throws InputError naming the bad rule
    // The shortest panel that holds `openings` of the widest kind with the studs between them.
    double shortestLengthForOpenings() const;
};

class WallFrameGenerator {
public:
    explicit WallFrameGenerator(WallFrameRules rules = {});

    Frame frame(std::uint64_t seed, int index) const;
    Instance instance(std::uint64_t seed, int index) const;
    // One panel at the origin (all its draws; demands are fixed by type).
    Frame panel(Rng& rng) const;

    const WallFrameRules& rules() const { return rules_; }
    static std::string instanceName(std::uint64_t seed, int index);

private:
    WallFrameRules rules_;
};

}  // namespace gantryplan
