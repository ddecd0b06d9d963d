// The stability atlas: each posture is F6 plus the stability analysis exactly as a user would
// run them one by one, the table does not depend on the threads, Ctrl+C's flag stops it.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>

#include "AnalysisModels.h"
#include "sinew/analysis/StabilityAtlas.h"
#include "sinew/dynamics/MakeSimulation.h"
#include "sinew/dynamics/Simulation.h"

using namespace sinew;
using namespace sinew::analysis;
using namespace sinew::testing;

namespace {
constexpr double kDeg = M_PI / 180;
}

TEST(AtlasAxis, ParsesRadiansDegreesAndRefusesNonsense) {
    AtlasAxis a;
    std::string error;
    ASSERT_TRUE(parseAtlasAxis("link1rz=-30deg:30deg:13", a, &error)) << error;
    EXPECT_EQ(a.dof, "link1rz");
    EXPECT_NEAR(a.from, -30 * kDeg, 1e-15);
    EXPECT_NEAR(a.to, 30 * kDeg, 1e-15);
    EXPECT_EQ(a.count, 13);
    EXPECT_NEAR(a.value(6), 0, 1e-15);
    EXPECT_NEAR(a.value(12), 30 * kDeg, 1e-15);
    ASSERT_TRUE(parseAtlasAxis("x=0.5:-0.5:1", a, &error)) << error;
    EXPECT_EQ(a.value(0), 0.5);  // one posture: the first bound
    for (const char* bad :
         {"link1rz", "=1:2:3", "link1rz=1:2", "link1rz=1:2:3:4", "link1rz=a:2:3", "link1rz=1:2:0",
          "link1rz=1:2:10001", "link1rz=1:2:2.5", "link1rz=nan:2:3", "link1rz=1:1e400:3"}) {
        error.clear();
        EXPECT_FALSE(parseAtlasAxis(bad, a, &error)) << bad;
        EXPECT_FALSE(error.empty()) << bad;
    }
}

TEST(StabilityAtlas, EachPostureIsF6AndStabilityAtThatPosture) {
    const model::Model m = shippedAt(20);
    const AtlasAxis axis{"link2rz", -10 * kDeg, 30 * kDeg, 5};
    const StabilityAtlas atlas = computeStabilityAtlas(m, {axis});
    ASSERT_TRUE(atlas.error.empty()) << atlas.error;
    ASSERT_EQ(atlas.points.size(), 5u);
    EXPECT_EQ(atlas.computed, 5u);
    EXPECT_FALSE(atlas.stopped);
    ASSERT_EQ(atlas.muscles.size(), m.muscles.size());
    for (int k = 0; k < axis.count; ++k) {
        // The same posture by hand: a fresh Simulation, F6, then the stability analysis.
        model::Diagnostics d;
        auto sim = dynamics::makeSimulation(m, d);
        ASSERT_TRUE(sim);
        sim->setPosition(sim->findDof("link2rz"), axis.value(k));
        const EquilibrationResult r = equilibrate(*sim);
        const AtlasPoint& p = atlas.points[k];
        ASSERT_TRUE(p.computed);
        EXPECT_NEAR(p.posture[0], axis.value(k), 1e-15);
        ASSERT_EQ(p.status, r.status) << k;
        if (!r.solved()) continue;
        const StabilityReport s = analyzeStability(*sim);
        EXPECT_DOUBLE_EQ(p.f, r.f);
        EXPECT_LT(p.maxResidual, 1e-9);
        double rightmost = -1e300;
        for (const Mode& mode : s.modes) rightmost = std::max(rightmost, mode.re);
        EXPECT_DOUBLE_EQ(p.maxRealPart, rightmost);
        EXPECT_EQ(p.unstableModes, s.count(ModeType::UNM) + s.count(ModeType::UOM));
        ASSERT_EQ(p.activations.size(), m.muscles.size());
        for (size_t i = 0; i < p.activations.size(); ++i)
            EXPECT_DOUBLE_EQ(p.activations[i], sim->activation(static_cast<int>(i)));
    }
    // At 20 degrees per joint: the tutorial's numbers (f = 128.9605, two UNM, 4.11 1/s).
    const AtlasPoint& at20 = atlas.points[3];
    ASSERT_TRUE(at20.solved());
    EXPECT_NEAR(at20.f, 128.9605, 5e-4);
    EXPECT_EQ(at20.unstableModes, 2);
    EXPECT_NEAR(at20.maxRealPart, 4.11, 5e-3);
}

TEST(StabilityAtlas, TheTableIsTheSameWhateverTheThreadsAndInfeasibleCellsSayWhy) {
    const model::Model m = shippedAt(20);
    const std::vector<AtlasAxis> axes{{"link1rz", -90 * kDeg, 90 * kDeg, 4},
                                      {"link2rz", -90 * kDeg, 90 * kDeg, 3}};
    AtlasOptions one, three;
    one.threads = 1;
    three.threads = 3;
    const StabilityAtlas a = computeStabilityAtlas(m, axes, one);
    const StabilityAtlas b = computeStabilityAtlas(m, axes, three);
    ASSERT_TRUE(a.error.empty()) << a.error;
    EXPECT_EQ(a.threads, 1);
    EXPECT_EQ(b.threads, 3);
    ASSERT_EQ(a.points.size(), 12u);
    ASSERT_EQ(b.points.size(), 12u);
    int infeasible = 0;
    for (size_t i = 0; i < a.points.size(); ++i) {
        const AtlasPoint &p = a.points[i], &q = b.points[i];
        EXPECT_EQ(p.posture, q.posture);
        EXPECT_EQ(p.status, q.status);
        // Bitwise: NaN (not solved) compares by its bits' meaning, so test it apart.
        EXPECT_TRUE(p.maxRealPart == q.maxRealPart ||
                    (std::isnan(p.maxRealPart) && std::isnan(q.maxRealPart)));
        EXPECT_EQ(p.f, q.f);
        EXPECT_EQ(p.activations, q.activations);
        EXPECT_EQ(p.message, q.message);
        if (p.status == EquilibrationStatus::Infeasible) {
            ++infeasible;
            EXPECT_FALSE(p.unbalancedDofs.empty());
            EXPECT_NE(p.message.find("cannot be balanced"), std::string::npos) << p.message;
            EXPECT_TRUE(std::isnan(p.maxRealPart));
        }
    }
    // Row-major: the first axis varies slowest.
    EXPECT_EQ(a.index({1, 2}), 5u);
    EXPECT_NEAR(a.points[5].posture[0], -30 * kDeg, 1e-12);
    EXPECT_NEAR(a.points[5].posture[1], 90 * kDeg, 1e-12);
    EXPECT_GT(infeasible, 0);  // at -90 degrees the muscles cannot hold the links
}

TEST(StabilityAtlas, AStopFlagEndsItWithWhatIsDone) {
    const model::Model m = shippedAt(20);
    std::atomic<bool> stop{false};
    AtlasOptions o;
    o.threads = 2;
    o.stop = &stop;
    size_t calls = 0;
    o.progress = [&](size_t done, size_t total) {
        ++calls;
        EXPECT_EQ(total, 400u);
        if (done == 7) stop.store(true);  // as Ctrl+C would, from another thread
    };
    const StabilityAtlas a = computeStabilityAtlas(m, {{"link1rz", -0.5, 0.5, 400}}, o);
    EXPECT_TRUE(a.stopped);
    EXPECT_GE(a.computed, 7u);
    EXPECT_LE(a.computed, 9u);  // each thread finishes the posture it is on
    EXPECT_EQ(calls, a.computed);
    for (const AtlasPoint& p : a.points) EXPECT_EQ(p.posture.size(), 1u);
}

TEST(StabilityAtlas, EachPointIsReportedAsItFinishesAsTheTableHoldsIt) {
    const model::Model m = shippedAt(20);
    AtlasOptions o;
    o.threads = 2;
    std::vector<AtlasPoint> seen(6);
    std::vector<int> times(6, 0);
    size_t progressCalls = 0, pointsBeforeProgress = 0;
    o.pointDone = [&](size_t i, const AtlasPoint& p) {
        ASSERT_LT(i, seen.size());
        seen[i] = p;
        ++times[i];
        ++pointsBeforeProgress;
    };
    o.progress = [&](size_t done, size_t) {
        ++progressCalls;
        EXPECT_EQ(pointsBeforeProgress, done);  // each point is reported before its progress
    };
    const StabilityAtlas a = computeStabilityAtlas(
        m, {{"link1rz", -10 * kDeg, 10 * kDeg, 3}, {"link2rz", 0, 0.2, 2}}, o);
    ASSERT_TRUE(a.error.empty()) << a.error;
    EXPECT_EQ(progressCalls, 6u);
    for (size_t i = 0; i < seen.size(); ++i) {
        EXPECT_EQ(times[i], 1) << i;
        const AtlasPoint& p = a.points[i];
        EXPECT_TRUE(seen[i].computed);
        EXPECT_EQ(seen[i].posture, p.posture);
        EXPECT_EQ(seen[i].status, p.status);
        // Bit for bit (NaN for a posture that was not solved).
        EXPECT_TRUE(seen[i].maxRealPart == p.maxRealPart ||
                    (std::isnan(seen[i].maxRealPart) && std::isnan(p.maxRealPart)));
        EXPECT_EQ(seen[i].f, p.f);
        EXPECT_EQ(seen[i].activations, p.activations);
    }
}

TEST(StabilityAtlas, BadRequestsAreRefusedWithTheirReason) {
    const model::Model m = shippedAt(20);
    EXPECT_NE(computeStabilityAtlas(m, {}).error.find("no DOF to sweep"), std::string::npos);
    const std::string unknown = computeStabilityAtlas(m, {{"link1ry", 0, 1, 2}}).error;
    EXPECT_NE(unknown.find("no DOF named 'link1ry' (closest: 'link1rz')"), std::string::npos)
        << unknown;
    EXPECT_NE(computeStabilityAtlas(m, {{"link1rz", 0, 1, 2}, {"LINK1RZ", 0, 1, 2}})
                  .error.find("swept twice"),
              std::string::npos);
    const std::string big =
        computeStabilityAtlas(m, {{"link1rz", 0, 1, 10000}, {"link2rz", 0, 1, 10000}}).error;
    EXPECT_NE(big.find("more than 1000000 postures"), std::string::npos) << big;
    EXPECT_NE(computeStabilityAtlas(m, {{"link1rz", 0, NAN, 2}}).error.find("finite"),
              std::string::npos);
}
