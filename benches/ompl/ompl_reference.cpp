// OMPL's planners on a cspace problem, timed the way cspace's own benches time cspace: the
// reference side of "measured in one run beside OMPL" (BENCHMARKS.md, issues 11 and 13).
//
// Not part of the Rust build: it needs OMPL's C++ library (Debian: `apt-get install
// libompl-dev`, OMPL 1.5, the version of the reference figures in ../shared/bench-scenes/).
// `benches/ompl/run.py` converts a scene file to the plain problem text read here, builds this
// file with g++ and runs it; see that script for the commands.
//
// Problem text (whitespace separated): `base_x base_y  n  l_1 … l_n  relative(0|1)  m
// (cx cy r)×m  start_1 … start_n  goal_1 … goal_n`. Collision semantics are those of the
// bench problems: links are zero-width segments, a configuration collides when a link touches
// a closed disc, no self-collision, unlimited joints (each joint an SO(2), the C-space a torus).
//
// The metric is cspace's: Euclidean on the torus (the square root of the summed squared SO(2)
// distances, where OMPL's compound space would sum them), so the maximum extent is √n·π and OMPL's
// default motion resolution (1 % of it) is the step of cspace's benches: 0.0444 rad for 2 joints,
// 0.0831 rad for 7. OMPL's nearest neighbours (GNAT) and its motion validator use this metric.
//
// Modes (one line of output; one seed per process, since OMPL's seed can be set only once):
//   build N SEED    PRM's roadmap grown until it holds N milestones (OMPL's constructRoadmap,
//                   its default k = 10)
//   prm-first SEED  PRM::solve from an empty roadmap to the first solution of the query
//   rrtc-first SEED RRTConnect::solve to the first solution of the query
//   rrtc-warm N SEED  the same, N times in one process after one untimed solve: the median
//                   of warm runs (cspace's rrt_timing times its runs in one process, warm;
//                   a process's first solve also pays for cold caches and first page faults)
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/RandomNumbers.h>
#include <ompl/util/Console.h>
#include <ompl/base/PlannerData.h>

#include <algorithm>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct Problem {
    double bx = 0, by = 0;
    std::vector<double> links;
    bool relative = true;
    std::vector<double> cx, cy, r;
    std::vector<double> start, goal;
};

static Problem read_problem(const char *path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(std::string("cannot read ") + path);
    Problem p;
    size_t n = 0, m = 0;
    int rel = 1;
    in >> p.bx >> p.by >> n;
    p.links.resize(n);
    for (auto &l : p.links) in >> l;
    in >> rel >> m;
    p.relative = rel != 0;
    p.cx.resize(m); p.cy.resize(m); p.r.resize(m);
    for (size_t i = 0; i < m; ++i) in >> p.cx[i] >> p.cy[i] >> p.r[i];
    p.start.resize(n); p.goal.resize(n);
    for (auto &a : p.start) in >> a;
    for (auto &a : p.goal) in >> a;
    if (!in) throw std::runtime_error(std::string("malformed problem text in ") + path);
    return p;
}

// Squared distance from (px, py) to the segment a–b.
static inline double seg_dist2(double ax, double ay, double bx, double by, double px, double py) {
    const double dx = bx - ax, dy = by - ay;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / len2 : 0.0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    const double ex = ax + t * dx - px, ey = ay + t * dy - py;
    return ex * ex + ey * ey;
}

class ArmValidity : public ob::StateValidityChecker {
public:
    ArmValidity(const ob::SpaceInformationPtr &si, const Problem &p) : ob::StateValidityChecker(si), p_(p) {}
    bool isValid(const ob::State *state) const override {
        const auto *s = state->as<ob::CompoundState>();
        double x = p_.bx, y = p_.by, a = 0;
        for (size_t i = 0; i < p_.links.size(); ++i) {
            const double q = s->as<ob::SO2StateSpace::StateType>(i)->value;
            a = p_.relative ? a + q : q;
            const double nx = x + p_.links[i] * std::cos(a), ny = y + p_.links[i] * std::sin(a);
            for (size_t j = 0; j < p_.r.size(); ++j)
                if (seg_dist2(x, y, nx, ny, p_.cx[j], p_.cy[j]) <= p_.r[j] * p_.r[j]) return false;
            x = nx; y = ny;
        }
        return true;
    }
private:
    Problem p_;
};

// The torus with cspace's metric (see the top of this file).
class TorusSpace : public ob::CompoundStateSpace {
public:
    double distance(const ob::State *a, const ob::State *b) const override {
        const auto *ca = a->as<ob::CompoundState>();
        const auto *cb = b->as<ob::CompoundState>();
        double sum = 0;
        for (unsigned i = 0; i < componentCount_; ++i) {
            const double d = components_[i]->distance(ca->components[i], cb->components[i]);
            sum += d * d;
        }
        return std::sqrt(sum);
    }
    double getMaximumExtent() const override { return std::sqrt(double(componentCount_)) * M_PI; }
};

static ob::SpaceInformationPtr make_si(const Problem &p) {
    auto space = std::make_shared<TorusSpace>();
    for (size_t i = 0; i < p.links.size(); ++i) space->addSubspace(std::make_shared<ob::SO2StateSpace>(), 1.0);
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker(std::make_shared<ArmValidity>(si, p));
    si->setup();  // OMPL's default motion resolution: 1 % of the space's maximum extent
    return si;
}

static ob::ProblemDefinitionPtr make_pdef(const ob::SpaceInformationPtr &si, const Problem &p) {
    ob::ScopedState<ob::CompoundStateSpace> s(si), g(si);
    for (size_t i = 0; i < p.links.size(); ++i) {
        s->as<ob::SO2StateSpace::StateType>(i)->value = p.start[i];
        g->as<ob::SO2StateSpace::StateType>(i)->value = p.goal[i];
    }
    // Into OMPL's [-π, π) (π itself becomes -π, the same angle).
    si->enforceBounds(s.get());
    si->enforceBounds(g.get());
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(s, g);
    return pdef;
}

using Clock = std::chrono::steady_clock;
static double ms_since(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

int main(int argc, char **argv) {
    if (argc < 4) {
        std::cerr << "usage: ompl_reference PROBLEM build N SEED | prm-first SEED | rrtc-first SEED | rrtc-warm N SEED\n";
        return 2;
    }
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    try {
        const Problem p = read_problem(argv[1]);
        const std::string mode = argv[2];
        auto si = make_si(p);
        const double resolution = si->getStateValidityCheckingResolution() * si->getMaximumExtent();
        if (mode == "build") {
            if (argc < 5) throw std::runtime_error("build needs N and SEED");
            const unsigned n = std::stoul(argv[3]);
            const unsigned seed = std::stoul(argv[4]);
            ompl::RNG::setSeed(seed + 1);  // OMPL refuses seed 0
            auto prm = std::make_shared<og::PRM>(si);
            prm->setProblemDefinition(make_pdef(si, p));
            prm->setup();
            og::PRM *raw = prm.get();
            const auto t = Clock::now();
            prm->constructRoadmap(ob::PlannerTerminationCondition([raw, n] { return raw->milestoneCount() >= n; }));
            const double ms = ms_since(t);
            std::printf("build n=%u seed=%u: %.2f ms, milestones %u, edges %u, resolution %.4f rad\n", n, seed, ms,
                        raw->milestoneCount(), raw->edgeCount(), resolution);
        } else if (mode == "prm-first" || mode == "rrtc-first") {
            const unsigned seed = std::stoul(argv[3]);
            ompl::RNG::setSeed(seed + 1);
            ob::PlannerPtr planner;
            if (mode == "prm-first") planner = std::make_shared<og::PRM>(si);
            else planner = std::make_shared<og::RRTConnect>(si);
            planner->setProblemDefinition(make_pdef(si, p));
            planner->setup();
            const auto t = Clock::now();
            // PRM grows until the query is solved; RRTConnect stops at its first connection.
            const ob::PlannerStatus status = planner->solve(ob::timedPlannerTerminationCondition(30.0));
            const double ms = ms_since(t);
            std::printf("%s seed=%u: %.3f ms, solved %d, resolution %.4f rad\n", mode.c_str(), seed, ms,
                        status == ob::PlannerStatus::EXACT_SOLUTION ? 1 : 0, resolution);
        } else if (mode == "rrtc-warm") {
            if (argc < 5) throw std::runtime_error("rrtc-warm needs N and SEED");
            const unsigned n = std::stoul(argv[3]);
            const unsigned seed = std::stoul(argv[4]);
            if (n == 0) throw std::runtime_error("rrtc-warm needs N > 0");
            ompl::RNG::setSeed(seed + 1);
            std::vector<double> times, nodes;
            unsigned solved = 0;
            // Run 0 warms the process up and is not timed; each run has a planner of its own,
            // set up before its timer starts, as in rrtc-first.
            for (unsigned i = 0; i <= n; ++i) {
                auto planner = std::make_shared<og::RRTConnect>(si);
                planner->setProblemDefinition(make_pdef(si, p));
                planner->setup();
                const auto t = Clock::now();
                const ob::PlannerStatus status = planner->solve(ob::timedPlannerTerminationCondition(30.0));
                const double ms = ms_since(t);
                if (i == 0) continue;
                ob::PlannerData data(si);
                planner->getPlannerData(data);
                times.push_back(ms);
                nodes.push_back(data.numVertices());
                solved += status == ob::PlannerStatus::EXACT_SOLUTION ? 1 : 0;
            }
            std::sort(times.begin(), times.end());
            std::sort(nodes.begin(), nodes.end());
            std::printf("rrtc-warm seed=%u: %.4f ms median of %u warm runs, solved %u, median %g tree nodes, resolution %.4f rad\n",
                        seed, times[n / 2], n, solved, nodes[n / 2], resolution);
        } else {
            throw std::runtime_error("unknown mode " + mode);
        }
    } catch (const std::exception &e) {
        std::cerr << "ompl_reference: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
