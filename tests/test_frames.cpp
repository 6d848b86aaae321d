// Floor cassettes, wall panels and multi-frame tables: counts, demands by connection type,
// geometry, determinism and the task-count targets (docs/generator.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "gantryplan/core/Error.h"
#include "gantryplan/environments/FrameGenerator.h"
#include "gantryplan/environments/TaskCountTarget.h"
#include "gantryplan/highlevel/InstanceJson.h"

using namespace gantryplan;

namespace {
constexpr double kEps = 1e-9;

double distanceToSegment(const Point3& p, const FrameMember& m) {
    const double dx = m.end.x - m.start.x, dy = m.end.y - m.start.y, len2 = dx * dx + dy * dy;
    const double t = len2 > 0 ? std::clamp(((p.x - m.start.x) * dx + (p.y - m.start.y) * dy) / len2, 0.0, 1.0) : 0.0;
    return std::hypot(p.x - (m.start.x + t * dx), p.y - (m.start.y + t * dy));
}

bool inside(const Point3& p, const FrameBox& b) {
    return p.x >= b.min.x - kEps && p.x <= b.maxX() + kEps && p.y >= b.min.y - kEps && p.y <= b.maxY() + kEps;
}

// Every connection joins its two members: on the centre line of one, at most a member's width
// (face nailing) from the other; inside its frame's box and the workspace.
void checkConnectionsJoinTheirMembers(const Frame& f, double thickness) {
    for (size_t i = 0; i < f.tasks.size(); ++i) {
        const FrameConnection& t = f.tasks[i];
        SCOPED_TRACE("task " + std::to_string(i + 1) + " " + toString(t.type));
        ASSERT_GE(t.members[0], 0);
        ASSERT_GE(t.members[1], 0);
        ASSERT_LT(t.members[1], static_cast<int>(f.members.size()));
        const double a = distanceToSegment(t.position, f.members[t.members[0]]);
        const double b = distanceToSegment(t.position, f.members[t.members[1]]);
        EXPECT_LT(std::min(a, b), 1e-7);
        EXPECT_LE(std::max(a, b), thickness + 1e-7);
        EXPECT_EQ(f.members[t.members[0]].frame, t.frame);
        EXPECT_TRUE(inside(t.position, f.frames.at(t.frame)));
        EXPECT_TRUE(t.position.x >= 0 && t.position.x <= f.workspaceWidth && t.position.y >= 0 && t.position.y <= f.workspaceDepth);
        EXPECT_GT(t.demandNails, 0);
    }
}

// The storage on the boundary, facing no frame (the paper's "outside the range of the frame").
void checkStorageFacesNoFrame(const Frame& f) {
    const Point3& s = f.storage;
    const bool bottomOrTop = std::fabs(s.y) < kEps || std::fabs(s.y - f.workspaceDepth) < kEps;
    const bool leftOrRight = std::fabs(s.x) < kEps || std::fabs(s.x - f.workspaceWidth) < kEps;
    ASSERT_TRUE(bottomOrTop || leftOrRight) << s.x << "," << s.y;
    for (const FrameBox& b : f.frames) {
        if (bottomOrTop) EXPECT_FALSE(s.x > b.min.x + kEps && s.x < b.maxX() - kEps) << "storage faces a frame";
        else EXPECT_FALSE(s.y > b.min.y + kEps && s.y < b.maxY() - kEps) << "storage faces a frame";
    }
}

std::vector<const FrameMember*> membersOf(const Frame& f, MemberKind kind) {
    std::vector<const FrameMember*> out;
    for (const FrameMember& m : f.members)
        if (m.kind == kind) out.push_back(&m);
    return out;
}

FrameRules wallRules(double length, int openings) {
    FrameRules r;
    r.kind = FrameKind::Wall;
    r.wall.lengthMin = r.wall.lengthMax = length;
    r.wall.openings = openings;
    return r;
}
}  // namespace

TEST(FloorFrames, CountsFollowJoistsStrongJoistsBlockingAndPlies) {
    for (int joists : {5, 12, 40})
        for (int rows : {0, 1, 3})
            for (bool doubled : {false, true})
                for (StrongJoists strong : {StrongJoists::EndsAndMiddle, StrongJoists::Ends, StrongJoists::None}) {
                    FloorFrameRules r;
                    r.crossJoists = joists;
                    r.blockingRows = rows;
                    r.doubledStrongJoists = doubled;
                    r.strongJoists = strong;
                    SCOPED_TRACE(std::to_string(joists) + " joists, " + std::to_string(rows) + " rows, " + toString(strong) +
                                 (doubled ? " doubled" : ""));
                    const Frame f = FloorFrameGenerator(r).frame(5, 1);
                    const int strongJoists = strong == StrongJoists::None ? 0
                                             : strong == StrongJoists::Ends ? 2
                                                                            : 2 + joists % 2;
                    const int plies = joists + (doubled ? strongJoists : 0);
                    EXPECT_EQ(static_cast<int>(membersOf(f, MemberKind::Joist).size()), plies);
                    EXPECT_EQ(f.count(ConnectionType::StrongJoistToHeader), 2 * strongJoists * (doubled ? 2 : 1));
                    EXPECT_EQ(f.count(ConnectionType::JoistToHeader) + f.count(ConnectionType::StrongJoistToHeader), 2 * plies);
                    EXPECT_EQ(f.count(ConnectionType::BlockingToJoist), 2 * rows * (joists - 1));
                    EXPECT_EQ(static_cast<int>(membersOf(f, MemberKind::Blocking).size()), rows * (joists - 1));
                    // Ply nailing: every stretch between blocking rows, at most 0.6 m apart.
                    const double stretch = f.bounds().depth / (rows + 1);
                    const int perStretch = std::max(1, static_cast<int>(std::ceil(stretch / 0.6 - 1e-9)) - 1);
                    EXPECT_EQ(f.count(ConnectionType::JoistPlies), doubled ? strongJoists * (rows + 1) * perStretch : 0);
                    EXPECT_EQ(f.bays.size(), static_cast<size_t>(joists - 1));
                    checkConnectionsJoinTheirMembers(f, r.memberThickness);
                    checkStorageFacesNoFrame(f);
                    if (HasFailure()) return;
                }
}

TEST(FloorFrames, DemandsByConnectionType) {
    FloorFrameRules r;
    r.crossJoists = 15;
    r.blockingRows = 2;
    r.doubledStrongJoists = true;
    for (int i = 0; i < 20; ++i) {
        const Frame f = FloorFrameGenerator(r).frame(9, i);
        std::set<int> standard;
        for (const FrameConnection& t : f.tasks) {
            switch (t.type) {
                case ConnectionType::JoistToHeader: standard.insert(t.demandNails); break;
                case ConnectionType::StrongJoistToHeader: standard.insert(t.demandNails / 2); break;
                case ConnectionType::BlockingToJoist: EXPECT_EQ(t.demandNails, 3); break;
                case ConnectionType::JoistPlies: EXPECT_EQ(t.demandNails, 2); break;
                default: ADD_FAILURE() << "a wall connection in a floor frame: " << toString(t.type);
            }
            if (t.type == ConnectionType::StrongJoistToHeader) {
                EXPECT_EQ(t.demandNails % 2, 0);
            }
        }
        ASSERT_EQ(standard.size(), 1u);  // one standard demand per instance, strong joints twice it
        EXPECT_GE(*standard.begin(), 5);
        EXPECT_LE(*standard.begin(), 11);
    }
    r.demandDraw = DemandDraw::PerTask;
    std::set<int> drawn;
    for (const FrameConnection& t : FloorFrameGenerator(r).frame(9, 0).tasks)
        if (t.type == ConnectionType::JoistToHeader) drawn.insert(t.demandNails);
    EXPECT_GT(drawn.size(), 3u);
}

TEST(FloorFrames, BlockingIsStaggeredBetweenNeighbouringJoists) {
    FloorFrameRules r;
    r.crossJoists = 8;
    r.blockingRows = 1;
    const Frame f = FloorFrameGenerator(r).frame(3, 0);
    const auto blocks = membersOf(f, MemberKind::Blocking);
    ASSERT_EQ(blocks.size(), 7u);
    const auto joists = membersOf(f, MemberKind::Joist);
    for (size_t j = 0; j < blocks.size(); ++j) {
        EXPECT_DOUBLE_EQ(blocks[j]->start.x, joists[j]->start.x);
        EXPECT_DOUBLE_EQ(blocks[j]->end.x, joists[j + 1]->start.x);
        EXPECT_NEAR(blocks[j]->start.y - f.bounds().min.y, 0.5 * f.bounds().depth, r.memberThickness / 2 + kEps);
        // Neighbouring blocks meet a joist a member's width apart, so each can be end-nailed.
        if (j > 0) {
            EXPECT_NEAR(std::fabs(blocks[j]->start.y - blocks[j - 1]->start.y), r.memberThickness, 1e-9);
        }
    }
}

TEST(FloorFrames, LargeFramesGetAWorkspaceAroundThem) {
    FloorFrameRules r;
    r.crossJoists = 30;
    for (int i = 0; i < 30; ++i) {
        const Frame f = FloorFrameGenerator(r).frame(11, i);
        const FrameBox b = f.bounds();
        ASSERT_EQ(f.tasks.size(), 60u);
        // Margin sizing: 0.5-2 m on every side (centred), so the storage never faces the frame.
        EXPECT_GE(f.workspaceWidth - b.width, 1.0 - kEps);
        EXPECT_LE(f.workspaceWidth - b.width, 4.0 + kEps);
        EXPECT_GE(f.workspaceDepth - b.depth, 1.0 - kEps);
        EXPECT_NEAR(b.min.x, f.workspaceWidth - b.maxX(), 1e-9);
        checkStorageFacesNoFrame(f);
    }
    r.workspaceSizing = WorkspaceSizing::Ranges;  // the paper's 4-8 m cannot hold 29 x 0.5 m
    EXPECT_THROW(FloorFrameGenerator{r}, InputError);
    FloorFrameRules paper;
    EXPECT_TRUE(paper.isPaperFrame());
    EXPECT_EQ(FloorFrameGenerator(paper).frame(123, 0).generator, "paper-4.1-floor-frame");
}

TEST(WallPanels, OpeningsNeverOverlapAndKeepStudsBetweenThem) {
    for (int openings = 0; openings <= 4; ++openings)
        for (double spacing : {0.4, 0.6}) {
            FrameRules r = wallRules(3.0 * std::max(1, openings) + 0.5, openings);
            r.wall.studSpacing = spacing;
            r.wall.lengthMin = r.wall.shortestLengthForOpenings() + 0.3;  // tight panels too
            const WallFrameGenerator generator(r.wall);
            for (int i = 0; i < 40; ++i) {
                SCOPED_TRACE(std::to_string(openings) + " openings, spacing " + std::to_string(spacing) + ", #" + std::to_string(i));
                const Frame f = generator.frame(21, i);
                const double x0 = f.bounds().min.x, b = r.wall.memberThickness;
                auto local = [&](double x) { return x - x0; };
                const auto headers = membersOf(f, MemberKind::Header);
                ASSERT_EQ(static_cast<int>(headers.size()), openings);
                EXPECT_EQ(f.count(ConnectionType::KingToHeader), 2 * openings);
                EXPECT_EQ(f.count(ConnectionType::JackToKing), 2 * openings);
                EXPECT_EQ(f.count(ConnectionType::SillToJack), 2 * static_cast<int>(membersOf(f, MemberKind::Sill).size()));
                // Headers span king to king; neighbours are apart by the minimum studs.
                std::vector<std::pair<double, double>> spans;
                for (const FrameMember* h : headers) spans.push_back({local(h->start.x), local(h->end.x)});
                std::sort(spans.begin(), spans.end());
                std::vector<double> commons;
                for (const FrameMember* s : membersOf(f, MemberKind::Stud)) commons.push_back(local(s->start.x));
                for (size_t k = 0; k < spans.size(); ++k) {
                    const double from = k == 0 ? 0.0 : spans[k - 1].second, to = spans[k].first;
                    EXPECT_GT(to, from + b) << "openings overlap";
                    if (k == 0) continue;
                    const auto between = std::count_if(commons.begin(), commons.end(), [&](double x) { return x > from && x < to; });
                    EXPECT_GE(between, r.wall.minStudsBetweenOpenings);
                }
                // Common studs on layout (multiples of the spacing) or flush with the panel's ends.
                const double length = f.bounds().width;
                for (double x : commons) {
                    const double onLayout = std::fabs(x / spacing - std::round(x / spacing));
                    EXPECT_TRUE(onLayout < 1e-6 || std::fabs(x - b / 2) < 1e-9 || std::fabs(x - (length - b / 2)) < 1e-9) << x;
                }
                for (const FrameMember* c : membersOf(f, MemberKind::Cripple)) {
                    const double x = local(c->start.x);
                    EXPECT_LT(std::fabs(x / spacing - std::round(x / spacing)), 1e-6);
                    EXPECT_TRUE(std::any_of(spans.begin(), spans.end(), [&](auto s) { return x > s.first && x < s.second; }));
                }
                // No bay wider than the spacing except across an opening (or the last, short one).
                for (const FrameBay& bay : f.bays) {
                    const bool acrossOpening = std::any_of(spans.begin(), spans.end(), [&](auto s) {
                        return local(bay.x0) <= s.first + kEps && local(bay.x1) >= s.second - kEps;
                    });
                    if (!acrossOpening) {
                        EXPECT_LE(bay.x1 - bay.x0, spacing + 3.5 * b) << local(bay.x0);
                    }
                }
                checkConnectionsJoinTheirMembers(f, b);
                checkStorageFacesNoFrame(f);
                if (HasFailure()) return;
            }
        }
}

TEST(WallPanels, EveryJunctionIsAConnectionWithItsTypesNails) {
    FrameRules r = wallRules(9.0, 3);
    r.wall.doubledTopPlate = true;
    r.wall.nogginRows = 2;
    r.wall.doorShare = 0.5;
    // The nailing schedule of docs/generator.md.
    const std::map<ConnectionType, int> nails{
        {ConnectionType::StudToPlate, 2},     {ConnectionType::KingToHeader, 4},  {ConnectionType::JackToKing, 6},
        {ConnectionType::CrippleToHeader, 2}, {ConnectionType::CrippleToSill, 2}, {ConnectionType::SillToJack, 3},
        {ConnectionType::NogginToStud, 2},    {ConnectionType::CapToTopPlate, 2}};
    std::set<ConnectionType> seen;
    int windows = 0, doors = 0;
    for (int i = 0; i < 30; ++i) {
        const Frame f = WallFrameGenerator(r.wall).frame(4, i);
        std::map<int, std::vector<ConnectionType>> byMember;
        for (const FrameConnection& t : f.tasks) {
            EXPECT_EQ(t.demandNails, nails.at(t.type)) << toString(t.type);
            seen.insert(t.type);
            for (int m : t.members) byMember[m].push_back(t.type);
        }
        auto countOf = [&](int member, ConnectionType type) {
            return std::count(byMember[member].begin(), byMember[member].end(), type);
        };
        for (int m = 0; m < static_cast<int>(f.members.size()); ++m) {
            const FrameMember& member = f.members[m];
            SCOPED_TRACE(toString(member.kind) + " #" + std::to_string(m));
            switch (member.kind) {
                case MemberKind::Stud: EXPECT_EQ(countOf(m, ConnectionType::StudToPlate), 2); break;
                case MemberKind::KingStud:
                    EXPECT_EQ(countOf(m, ConnectionType::StudToPlate), 2);
                    EXPECT_EQ(countOf(m, ConnectionType::KingToHeader), 1);
                    EXPECT_EQ(countOf(m, ConnectionType::JackToKing), 1);
                    break;
                case MemberKind::JackStud:
                    EXPECT_EQ(countOf(m, ConnectionType::StudToPlate), 1);
                    EXPECT_EQ(countOf(m, ConnectionType::JackToKing), 1);
                    EXPECT_LE(countOf(m, ConnectionType::SillToJack), 1);
                    break;
                case MemberKind::Cripple:
                    EXPECT_EQ(countOf(m, ConnectionType::StudToPlate), 1);
                    EXPECT_EQ(countOf(m, ConnectionType::CrippleToHeader) + countOf(m, ConnectionType::CrippleToSill), 1);
                    break;
                case MemberKind::Header: EXPECT_EQ(countOf(m, ConnectionType::KingToHeader), 2); break;
                case MemberKind::Sill: EXPECT_EQ(countOf(m, ConnectionType::SillToJack), 2); break;
                case MemberKind::Noggin: EXPECT_EQ(countOf(m, ConnectionType::NogginToStud), 2); break;
                case MemberKind::CapPlate:
                    EXPECT_EQ(countOf(m, ConnectionType::CapToTopPlate),
                              static_cast<long>(std::ceil(f.bounds().width / r.wall.capNailSpacing - 1e-9)));
                    break;
                default: break;
            }
        }
        const int sills = static_cast<int>(membersOf(f, MemberKind::Sill).size());
        windows += sills, doors += 3 - sills;
        checkConnectionsJoinTheirMembers(f, r.wall.memberThickness);
        if (HasFailure()) return;
    }
    EXPECT_GT(windows, 20);
    EXPECT_GT(doors, 20);
    EXPECT_EQ(seen.size(), nails.size());  // every wall connection type occurs
}

TEST(WallPanels, SizeOptionsChangeTheCounts) {
    const Frame plain = WallFrameGenerator(wallRules(6.0, 0).wall).frame(1, 0);
    EXPECT_EQ(plain.tasks.size(), 2 * membersOf(plain, MemberKind::Stud).size());
    EXPECT_EQ(membersOf(plain, MemberKind::Stud).size(), 11u);  // 0.6 m on centre over 6 m, both ends
    FrameRules dense = wallRules(6.0, 0);
    dense.wall.studSpacing = 0.4;
    EXPECT_EQ(membersOf(WallFrameGenerator(dense.wall).frame(1, 0), MemberKind::Stud).size(), 16u);
    dense.wall.nogginRows = 1;
    dense.wall.doubledTopPlate = true;
    const Frame nogged = WallFrameGenerator(dense.wall).frame(1, 0);
    EXPECT_EQ(nogged.count(ConnectionType::NogginToStud), 2 * 15);
    EXPECT_EQ(nogged.count(ConnectionType::CapToTopPlate), 10);
    // A too-long list of openings, a bad spacing: one message naming the option.
    FrameRules crowded = wallRules(4.0, 3);
    try {
        crowded.validate();
        ADD_FAILURE() << "3 openings fit a 4 m wall";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("--wall-length"), std::string::npos) << e.what();
    }
    FrameRules sparse = wallRules(6.0, 1);
    sparse.wall.studSpacing = 2.0;
    EXPECT_THROW(sparse.validate(), InputError);
}

TEST(MultiFrame, FramesDoNotOverlapAndShareOneStorage) {
    FrameRules r;
    r.kind = FrameKind::Multi;
    std::set<size_t> counts;
    std::set<FrameKind> kinds;
    const FrameGenerator generator(r);
    for (int i = 0; i < 60; ++i) {
        SCOPED_TRACE("#" + std::to_string(i));
        const Frame f = generator.frame(8, i);
        counts.insert(f.frames.size());
        ASSERT_GE(f.frames.size(), 2u);
        ASSERT_LE(f.frames.size(), 4u);
        for (size_t a = 0; a < f.frames.size(); ++a) {
            kinds.insert(f.frames[a].kind);
            for (size_t b = a + 1; b < f.frames.size(); ++b) {
                const FrameBox &p = f.frames[a], &q = f.frames[b];
                const double gapX = std::max(q.min.x - p.maxX(), p.min.x - q.maxX());
                const double gapY = std::max(q.min.y - p.maxY(), p.min.y - q.maxY());
                EXPECT_GE(std::max(gapX, gapY), r.multi.gapMin - 1e-9) << a << " and " << b << " overlap or touch";
            }
            const FrameBox& box = f.frames[a];
            EXPECT_TRUE(box.min.x >= 0 && box.min.y >= 0 && box.maxX() <= f.workspaceWidth && box.maxY() <= f.workspaceDepth);
        }
        std::map<int, int> tasksPerFrame;
        for (const FrameConnection& t : f.tasks) ++tasksPerFrame[t.frame];
        EXPECT_EQ(tasksPerFrame.size(), f.frames.size());
        checkConnectionsJoinTheirMembers(f, 0.045);
        checkStorageFacesNoFrame(f);
        if (HasFailure()) return;
    }
    EXPECT_EQ(counts, (std::set<size_t>{2, 3, 4}));
    EXPECT_EQ(kinds, (std::set<FrameKind>{FrameKind::Floor, FrameKind::Wall}));
    r.multi.framesMin = r.multi.framesMax = 5;
    EXPECT_THROW(FrameGenerator{r}, InputError);
}

TEST(FrameGenerator, DeterministicBySeedAndIndexForEveryKind) {
    for (FrameKind kind : {FrameKind::Floor, FrameKind::Wall, FrameKind::Multi}) {
        FrameRules r;
        r.kind = kind;
        r.floor.crossJoists = 20;
        r.floor.blockingRows = 1;
        const FrameGenerator generator(r);
        const auto batch = generator.batch(77, 4);
        EXPECT_EQ(instanceToJson(generator.instance(77, 2)), instanceToJson(batch[2])) << toString(kind);
        EXPECT_EQ(instanceToJson(FrameGenerator(r).instance(77, 0)), instanceToJson(batch[0]));
        EXPECT_NE(batch[0].flatMatrix(), batch[1].flatMatrix()) << toString(kind);
        EXPECT_NE(generator.instance(78, 0).flatMatrix(), batch[0].flatMatrix()) << toString(kind);
        EXPECT_EQ(batch[3].name(), generator.instanceName(77, 3));
        EXPECT_EQ(batch[3].metadata().at("generator"), kind == FrameKind::Floor ? "floor-frame"
                                                       : kind == FrameKind::Wall ? "wall-panel"
                                                                                 : "multi-frame");
    }
    EXPECT_EQ(FrameGenerator().instanceName(1, 2), "frame-s1-002");
    FrameRules wall;
    wall.kind = FrameKind::Wall;
    EXPECT_EQ(FrameGenerator(wall).instanceName(1, 2), "wall-s1-002");
}

TEST(TaskCountTarget, TenToTwoHundredTasksForEveryKind) {
    for (FrameKind kind : {FrameKind::Floor, FrameKind::Wall, FrameKind::Multi})
        for (int target : {10, 20, 50, 100, 200}) {
            if (kind == FrameKind::Multi && target < 20) continue;  // two frames of 10 at least
            FrameRules base;
            base.kind = kind;
            const SizedFrameRules sized = sizeForTaskCount(base, target);
            const FrameGenerator generator(sized.rules);
            double total = 0;
            for (int i = 0; i < 10; ++i) {
                const int n = generator.instance(123, i).numTasks();
                total += n;
                if (kind == FrameKind::Floor) {
                    EXPECT_LE(std::abs(n - target), 2) << sized.description;  // exact by rule
                }
            }
            EXPECT_NEAR(total / 10, target, 0.1 * target) << toString(kind) << " " << sized.description;
        }
    EXPECT_THROW(sizeForTaskCount(FrameRules{}, 0), InputError);
}
