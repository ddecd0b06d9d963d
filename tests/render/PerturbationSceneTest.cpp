// Perturbations in the picture: the arrow of a force while it acts (and none outside its
// pulse), its pixels, a moment's double head, and the grid moving with a platform, from
// the shipped three_link_pendulum_push.nmcb through a real Simulation, as `sinew render
// --time` and the GUI's view draw it.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "sinew/dynamics/MakeSimulation.h"
#include "sinew/model/Compiler.h"
#include "sinew/render/Camera.h"
#include "sinew/render/OffscreenRenderer.h"
#include "sinew/render/Scene.h"

namespace sinew::render {
namespace {

std::unique_ptr<dynamics::Simulation> pushModel() {
    const model::LoadedModel loaded =
        model::loadModel(std::string(SINEW_MODELS) + "/three_link_pendulum_push.nmcb");
    EXPECT_TRUE(loaded.compiled.ok()) << loaded.compiled.diagnostics.format();
    if (!loaded.compiled.ok()) return nullptr;
    model::Diagnostics d;
    return dynamics::makeSimulation(*loaded.compiled.model, d);
}

std::vector<const Primitive*> loadPrimitives(const Scene& s) {
    std::vector<const Primitive*> out;
    for (const Primitive& p : s.primitives)
        if (p.role == PrimitiveRole::Load) out.push_back(&p);
    return out;
}

// Where link3's (0, 0.24, 0) is: the push's ApplicationPoint.
Eigen::Vector3d pushPoint(const dynamics::Snapshot& snap) {
    for (const auto& b : snap.bodies)
        if (b.name == "link3") return b.origin + b.rotation * Eigen::Vector3d(0, 0.24, 0);
    ADD_FAILURE() << "no link3";
    return Eigen::Vector3d::Zero();
}

TEST(PerturbationScene, AForceIsAnArrowFromItsPointWhileItsPulseActs) {
    auto sim = pushModel();
    ASSERT_TRUE(sim);
    // SquarePulse 0.5 0.1 0.1: 0.1 N along global +x on [0.5, 0.6).
    sim->setTime(0.55);
    const dynamics::Snapshot inside = sim->snapshot();
    ASSERT_EQ(inside.loads.size(), 1u);
    EXPECT_EQ(inside.loads[0].name, "push");
    EXPECT_FALSE(inside.loads[0].moment);
    EXPECT_NEAR((inside.loads[0].vector - Eigen::Vector3d(0.1, 0, 0)).norm(), 0, 1e-15);
    const Scene s = buildScene(inside, RenderPreferences{});
    const auto arrow = loadPrimitives(s);
    ASSERT_EQ(arrow.size(), 2u);  // shaft, head
    const Eigen::Vector3d tail = pushPoint(inside);
    const Eigen::Vector3d tip = tail + Eigen::Vector3d(0.1 / kForceArrowScale, 0, 0);
    EXPECT_NEAR((arrow[0]->points.front() - tail).norm(), 0, 1e-12);
    EXPECT_NEAR((arrow[1]->points.back() - tip).norm(), 0, 1e-12);
    EXPECT_NEAR((arrow[0]->points.back() - arrow[1]->points.front()).norm(), 0, 1e-12);
    for (const Primitive* p : arrow) {
        EXPECT_EQ(p->kind, PrimitiveKind::Tube);
        EXPECT_EQ(p->object, -1);  // not pickable
        EXPECT_EQ(p->color, kForceArrowColor);
        // Along +x: every point on the segment from tail to tip.
        for (const auto& q : p->points) {
            EXPECT_NEAR(q.y(), tail.y(), 1e-12);
            EXPECT_NEAR(q.z(), tail.z(), 1e-12);
        }
    }
    EXPECT_GT(arrow[1]->radii[0], arrow[0]->radii[0]);  // the head is wider than the shaft
    // The model's bounds (the camera's framing) leave the arrow out.
    const Scene without = [&] {
        dynamics::Snapshot quiet = inside;
        quiet.loads.clear();
        return buildScene(quiet, RenderPreferences{});
    }();
    EXPECT_EQ(s.modelMax, without.modelMax);

    for (double t : {0.0, 0.45, 0.6, 1.0}) {
        sim->setTime(t);
        const dynamics::Snapshot outside = sim->snapshot();
        EXPECT_TRUE(outside.loads.empty()) << t;
        EXPECT_TRUE(loadPrimitives(buildScene(outside, RenderPreferences{})).empty()) << t;
    }
}

TEST(PerturbationScene, TheArrowsPixelsAppearOnlyInsideThePulse) {
    OffscreenRenderer renderer;
    ASSERT_TRUE(renderer.valid()) << renderer.error();
    auto sim = pushModel();
    ASSERT_TRUE(sim);
    RenderPreferences prefs;
    prefs.showGrid = false;
    const int w = 960, h = 720;
    sim->setTime(0.55);
    const dynamics::Snapshot inside = sim->snapshot();
    const Scene on = buildScene(inside, prefs);
    const Camera c = namedView(on, "front", double(w) / h);
    const Image withArrow = renderer.render(on, c, w, h);
    sim->setTime(0.45);
    const Image without = renderer.render(buildScene(sim->snapshot(), prefs), c, w, h);
    ASSERT_FALSE(withArrow.empty());
    ASSERT_FALSE(without.empty());
    // Two points of the head (link3 leans 60 degrees to -x, so the first part of the +x
    // arrow runs inside its rounded end): orange now, not before.
    const Eigen::Vector3d tail = pushPoint(inside);
    int orange = 0;
    for (double along : {0.03, 0.04}) {
        const Eigen::Vector3d q = c.project(tail + Eigen::Vector3d(along, 0, 0), w, h);
        const int x = static_cast<int>(q.x()), y = static_cast<int>(q.y());
        const std::uint8_t* a = &withArrow.pixels[(static_cast<size_t>(y) * w + x) * 4];
        const std::uint8_t* b = &without.pixels[(static_cast<size_t>(y) * w + x) * 4];
        EXPECT_GT(a[0], a[1] + 40) << along;  // r > g > b: the arrow's orange, shaded
        EXPECT_GT(a[1], a[2] + 20) << along;
        EXPECT_NE(std::vector<int>(a, a + 3), std::vector<int>(b, b + 3)) << along;
        orange += a[0] > a[1] + 40;
    }
    EXPECT_EQ(orange, 2);
    // Every pixel that changed is near the arrow (within its length plus a few pixels).
    const Eigen::Vector3d mid = c.project(tail + Eigen::Vector3d(0.025, 0, 0), w, h);
    const Eigen::Vector3d end = c.project(tail + Eigen::Vector3d(0.05, 0, 0), w, h);
    const double reach = (end - mid).head<2>().norm() + 12;
    int changed = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = (static_cast<size_t>(y) * w + x) * 4;
            if (withArrow.pixels[i] == without.pixels[i] &&
                withArrow.pixels[i + 1] == without.pixels[i + 1] &&
                withArrow.pixels[i + 2] == without.pixels[i + 2])
                continue;
            ++changed;
            EXPECT_LT(std::hypot(x + 0.5 - mid.x(), y + 0.5 - mid.y()), reach) << x << "," << y;
        }
    EXPECT_GT(changed, 50);
}

TEST(PerturbationScene, AMomentHasTwoHeadsAlongItsAxisAndThePushItsOwnColour) {
    auto sim = pushModel();
    ASSERT_TRUE(sim);
    dynamics::Snapshot snap = sim->snapshot();
    dynamics::LoadSnapshot moment;
    moment.name = "twist";
    moment.moment = true;
    moment.point = Eigen::Vector3d(0, 0.3, 0);
    moment.vector = Eigen::Vector3d(0, 0, 0.1);  // 0.1 N m about +z: 0.2 m at 0.5 N m/m
    dynamics::LoadSnapshot push;
    push.name = "mouse push";
    push.interactive = true;
    push.point = Eigen::Vector3d(0.1, 0.5, 0);
    push.vector = Eigen::Vector3d(0, -1, 0);  // 1 N down: 0.5 m at 2 N/m
    snap.loads = {moment, push};
    const Scene s = buildScene(snap, RenderPreferences{});
    const auto arrows = loadPrimitives(s);
    ASSERT_EQ(arrows.size(), 5u);  // the moment: shaft and two heads; the push: shaft, head
    for (int k = 0; k < 3; ++k) EXPECT_EQ(arrows[k]->color, kMomentArrowColor);
    EXPECT_NEAR((arrows[2]->points.back() - Eigen::Vector3d(0, 0.3, 0.2)).norm(), 0, 1e-12);
    EXPECT_NEAR((arrows[2]->points.front() - arrows[1]->points.back()).norm(), 0, 1e-12);
    for (int k = 3; k < 5; ++k) EXPECT_EQ(arrows[k]->color, kPushArrowColor);
    EXPECT_NEAR((arrows[4]->points.back() - Eigen::Vector3d(0.1, 0, 0)).norm(), 0, 1e-12);
}

// The x positions of the grid's lines that run along z.
std::set<long> gridLinesAlongZ(const Scene& s, double unit) {
    std::set<long> out;
    for (const Primitive& p : s.primitives)
        if (p.role == PrimitiveRole::Grid)
            for (size_t k = 0; k + 1 < p.points.size(); k += 2)
                if (p.points[k].x() == p.points[k + 1].x())
                    out.insert(std::lround(p.points[k].x() / unit));
    return out;
}

TEST(PerturbationScene, TheGridMovesWithThePlatform) {
    auto sim = pushModel();
    ASSERT_TRUE(sim);
    // RampAndHold 3 0.3 -0.05 on base1tx (x): at rest before 3 s, 5 cm back after 3.3 s.
    sim->setTime(1.0);
    const dynamics::Snapshot rest = sim->snapshot();
    EXPECT_TRUE(rest.floorOffset.isZero(0));
    sim->setTime(3.5);
    EXPECT_NEAR((sim->snapshot().floorOffset - Eigen::Vector3d(-0.05, 0, 0)).norm(), 0, 1e-12);
    sim->setTime(3.15);  // halfway: the minimum-jerk ramp is at half the distance
    const dynamics::Snapshot moved = sim->snapshot();
    EXPECT_NEAR((moved.floorOffset - Eigen::Vector3d(-0.025, 0, 0)).norm(), 0, 1e-12);
    EXPECT_TRUE(moved.loads.empty());  // a Motion is no arrow
    // In millimetres: the lines at rest are on the grid's step (5 cm for this model), then
    // 2.5 cm off it.
    const auto before = gridLinesAlongZ(buildScene(rest, RenderPreferences{}), 1e-3);
    const auto after = gridLinesAlongZ(buildScene(moved, RenderPreferences{}), 1e-3);
    ASSERT_GE(before.size(), 5u);
    ASSERT_EQ(after.size(), before.size());
    long step = 0;
    for (auto it = std::next(before.begin()); it != before.end(); ++it)
        step = std::max(step, *it - *std::prev(it));
    ASSERT_EQ(step, 50);
    for (long x : before) EXPECT_EQ(((x % step) + step) % step, 0) << x;
    for (long x : after) EXPECT_EQ(((x + 25) % step + step) % step, 0) << x;
    // The base moved with it.
    EXPECT_NEAR(moved.bodies[0].origin.x() - rest.bodies[0].origin.x(), -0.025, 1e-12);
}

}  // namespace
}  // namespace sinew::render
