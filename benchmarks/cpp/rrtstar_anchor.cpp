// The C++ anchor of benchmarks/compiled_planners.py: OMPL's own RRT* on OMPL's own
// ReedsSheppStateSpace (with the ReedsSheppMotionValidator OMPL pairs with it), the footprint
// checked by a separating-axis test of the padded vehicle rectangle against convex pieces
// (the scene's triangulated polygons, boxes and projected mesh triangles) and the bounds,
// without FCL. Reads a problem file written by the benchmark script, prints one JSON line.
// With a second file of motions (x0 y0 yaw0 x1 y1 yaw1 per line), plans nothing and prints per
// motion: start valid, end valid, motion valid (OMPL's motion validator), segments, length and
// the curve's midpoint (x y yaw).
//
// Problem file (whitespace-separated): bounds xmin xmax ymin ymax / radius r / body front rear
// half / step s / range d / goal_bias g / start x y yaw / goal x y yaw / seed n / time t /
// max_iterations n (0: none) / pieces m, then per piece: n x0 y0 ... x(n-1) y(n-1).
#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

struct Piece {
    std::vector<double> x, y, nx, ny;  // vertices and unit edge normals (0 for empty edges)
    double box[4];                      // xmin xmax ymin ymax
};

struct Problem {
    double bounds[4], radius, front, rear, half, step, range, goal_bias, start[3], goal[3];
    double time_limit;
    unsigned long seed, max_iterations;
    std::vector<Piece> pieces;
};

const double kMargin = 1e-6;  // as the world's pre-filter: contacts closer count as collisions

bool read(const char *file, Problem &p) {
    std::ifstream in(file);
    std::string key;
    std::size_t m = 0;
    in >> key >> p.bounds[0] >> p.bounds[1] >> p.bounds[2] >> p.bounds[3] >> key >> p.radius
       >> key >> p.front >> p.rear >> p.half >> key >> p.step >> key >> p.range >> key
       >> p.goal_bias >> key >> p.start[0] >> p.start[1] >> p.start[2] >> key >> p.goal[0]
       >> p.goal[1] >> p.goal[2] >> key >> p.seed >> key >> p.time_limit >> key
       >> p.max_iterations >> key >> m;
    for (std::size_t j = 0; j < m && in; ++j) {
        Piece piece;
        std::size_t n = 0;
        in >> n;
        piece.x.resize(n);
        piece.y.resize(n);
        for (std::size_t k = 0; k < n; ++k) in >> piece.x[k] >> piece.y[k];
        piece.box[0] = piece.box[2] = std::numeric_limits<double>::infinity();
        piece.box[1] = piece.box[3] = -std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < n; ++k) {
            double ex = piece.x[(k + 1) % n] - piece.x[k], ey = piece.y[(k + 1) % n] - piece.y[k];
            double norm = std::hypot(ex, ey);
            piece.nx.push_back(norm > 0 ? ey / norm : 0.0);
            piece.ny.push_back(norm > 0 ? -ex / norm : 0.0);
            piece.box[0] = std::min(piece.box[0], piece.x[k]);
            piece.box[1] = std::max(piece.box[1], piece.x[k]);
            piece.box[2] = std::min(piece.box[2], piece.y[k]);
            piece.box[3] = std::max(piece.box[3], piece.y[k]);
        }
        p.pieces.push_back(piece);
    }
    return static_cast<bool>(in);
}

// Whether an axis (ax, ay) separates the rectangle (centre, heading c s, half extents hl hw)
// from the piece by more than the margin.
bool apart(const Piece &q, double cx, double cy, double c, double s, double hl, double hw,
           double ax, double ay) {
    double r = hl * std::fabs(c * ax + s * ay) + hw * std::fabs(-s * ax + c * ay);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t k = 0; k < q.x.size(); ++k) {
        double d = (q.x[k] - cx) * ax + (q.y[k] - cy) * ay;
        lo = std::min(lo, d);
        hi = std::max(hi, d);
    }
    return lo > r + kMargin || hi < -r - kMargin;
}

bool footprint_free(const Problem &p, double x, double y, double yaw) {
    double c = std::cos(yaw), s = std::sin(yaw);
    const double lx[4] = {-p.rear, p.front, p.front, -p.rear};
    const double ly[4] = {-p.half, -p.half, p.half, p.half};
    double box[4] = {1e300, -1e300, 1e300, -1e300};
    for (int k = 0; k < 4; ++k) {
        double px = x + c * lx[k] - s * ly[k], py = y + s * lx[k] + c * ly[k];
        if (px < p.bounds[0] || px > p.bounds[1] || py < p.bounds[2] || py > p.bounds[3])
            return false;
        box[0] = std::min(box[0], px);
        box[1] = std::max(box[1], px);
        box[2] = std::min(box[2], py);
        box[3] = std::max(box[3], py);
    }
    double m = 0.5 * (p.front - p.rear), hl = 0.5 * (p.front + p.rear), hw = p.half;
    double cx = x + c * m, cy = y + s * m;
    for (const Piece &q : p.pieces) {
        if (q.box[0] > box[1] + kMargin || q.box[1] < box[0] - kMargin ||
            q.box[2] > box[3] + kMargin || q.box[3] < box[2] - kMargin)
            continue;
        bool separated = apart(q, cx, cy, c, s, hl, hw, c, s) || apart(q, cx, cy, c, s, hl, hw, -s, c);
        for (std::size_t e = 0; !separated && e < q.nx.size(); ++e)
            separated = (q.nx[e] != 0.0 || q.ny[e] != 0.0) &&
                        apart(q, cx, cy, c, s, hl, hw, q.nx[e], q.ny[e]);
        if (!separated) return false;
    }
    return true;
}

// OMPL's ReedsSheppStateSpace is an SE2StateSpace, a compound space, whose validSegmentCount
// is the largest of its components' counts: the positions' straight-line distance and the
// heading change, each at its share of the resolution, not the Reeds-Shepp length. A sideways
// motion of 4.75 m between poses 1 m apart (radius 3 m, the bounds of angled-bay-kerbs, step
// 0.1 m) was checked at 11 poses, 0.43 m apart: thin obstacles (the 0.15 m kerbs) were
// crossed between two checked poses. Counted by the path's length, as the world's motion check
// counts (ceil(length / step) pieces, StateSpace's own rule), the motions are checked at the
// resolution of ours.
class LengthCountedReedsShepp : public ob::ReedsSheppStateSpace {
public:
    using ob::ReedsSheppStateSpace::ReedsSheppStateSpace;
    unsigned int validSegmentCount(const ob::State *a, const ob::State *b) const override {
        return ob::StateSpace::validSegmentCount(a, b);
    }
};

ob::SpaceInformationPtr space_information(const Problem &p) {
    auto space = std::make_shared<LengthCountedReedsShepp>(p.radius);
    ob::RealVectorBounds bounds(2);
    bounds.setLow(0, p.bounds[0]);
    bounds.setHigh(0, p.bounds[1]);
    bounds.setLow(1, p.bounds[2]);
    bounds.setHigh(1, p.bounds[3]);
    space->setBounds(bounds);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([&p](const ob::State *state) {
        const auto *se2 = state->as<ob::SE2StateSpace::StateType>();
        return footprint_free(p, se2->getX(), se2->getY(), se2->getYaw());
    });
    si->setMotionValidator(std::make_shared<ob::ReedsSheppMotionValidator>(si));
    si->setStateValidityCheckingResolution(p.step / space->getMaximumExtent());
    si->setup();
    return si;
}

// The check mode: the anchor's answers on the motions of a file (see the header).
int check_motions(const ob::SpaceInformationPtr &si, const char *file) {
    std::ifstream in(file);
    const auto &space = si->getStateSpace();
    ob::ScopedState<> a(space), b(space), mid(space);
    double q[6];
    std::cout.precision(17);
    while (in >> q[0] >> q[1] >> q[2] >> q[3] >> q[4] >> q[5]) {
        for (int k = 0; k < 3; ++k) {
            a[k] = q[k];
            b[k] = q[3 + k];
        }
        std::cout << si->isValid(a.get()) << " " << si->isValid(b.get()) << " "
                  << si->checkMotion(a.get(), b.get()) << " "
                  << space->validSegmentCount(a.get(), b.get()) << " "
                  << si->distance(a.get(), b.get()) << " ";
        space->interpolate(a.get(), b.get(), 0.5, mid.get());
        std::cout << mid[0] << " " << mid[1] << " " << mid[2] << "\n";
    }
    return in.eof() ? 0 : 2;
}

}  // namespace

int main(int argc, char **argv) {
    Problem p;
    if (argc < 2 || argc > 3 || !read(argv[1], p)) {
        std::cerr << "usage: rrtstar_anchor PROBLEM_FILE [MOTIONS_FILE] (see the header of the "
                     "source)\n";
        return 2;
    }
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(p.seed);
    auto si = space_information(p);
    if (argc == 3) return check_motions(si, argv[2]);
    auto space = si->getStateSpace();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> start(space), goal(space);
    for (int k = 0; k < 3; ++k) {
        start[k] = p.start[k];
        goal[k] = p.goal[k];
    }
    pdef->setStartAndGoalStates(start, goal);
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
    auto planner = std::make_shared<og::RRTstar>(si);
    planner->setRange(p.range);
    planner->setGoalBias(p.goal_bias);
    planner->setKNearest(false);
    planner->setProblemDefinition(pdef);
    planner->setup();
    auto t0 = std::chrono::steady_clock::now();
    auto seconds = [&t0] {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    double first = -1.0;
    pdef->setIntermediateSolutionCallback(
        [&](const ob::Planner *, const std::vector<const ob::State *> &, const ob::Cost) {
            if (first < 0) first = seconds();
        });
    ob::PlannerTerminationCondition ptc([&] {
        return seconds() >= p.time_limit ||
               (p.max_iterations > 0 && planner->numIterations() >= p.max_iterations);
    });
    planner->solve(ptc);
    double elapsed = seconds();
    ob::PlannerData data(si);
    planner->getPlannerData(data);
    bool solved = pdef->hasExactSolution();
    double length = solved ? pdef->getSolutionPath()->length() : -1.0;
    std::cout << "{\"iterations\": " << planner->numIterations()
              << ", \"vertices\": " << data.numVertices() << ", \"solved\": "
              << (solved ? "true" : "false") << ", \"length\": "
              << (solved ? std::to_string(length) : std::string("null"))
              << ", \"first_solution_time\": "
              << (first >= 0 ? std::to_string(first) : std::string("null"))
              << ", \"elapsed\": " << elapsed << "}" << std::endl;
    return 0;
}
