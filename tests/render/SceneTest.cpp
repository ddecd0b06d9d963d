#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "TestScenes.h"
#include "sinew/render/MuscleColoring.h"
#include "sinew/render/Scene.h"

namespace sinew::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<const Primitive*> ofObject(const Scene& s, const std::string& name, PrimitiveRole role) {
    std::vector<const Primitive*> out;
    const int id = s.findObject(name);
    for (const Primitive& p : s.primitives)
        if (p.object == id && p.role == role) out.push_back(&p);
    return out;
}

TEST(Scene, ObjectsAreBodiesThenMusclesInFileOrder) {
    const auto snap = sinew::testing::threeLinkPendulum();
    const Scene s = buildScene(snap, RenderPreferences{});
    ASSERT_EQ(s.objects.size(), 14u);
    EXPECT_EQ(s.objects[0].name, "base");
    EXPECT_EQ(s.objects[3].name, "link3");
    EXPECT_EQ(s.objects[4].name, "MuscleLink1A");
    EXPECT_EQ(s.objects[4].kind, SceneObjectKind::Muscle);
    EXPECT_EQ(s.findObject("musclelink12b"), 11);
    EXPECT_EQ(s.findObject("nothing"), -1);
}

TEST(Scene, LinksAreCapsulesFromJointToChildJoint) {
    const auto snap = sinew::testing::threeLinkPendulum();
    const Scene s = buildScene(snap, RenderPreferences{});
    for (int i = 1; i <= 3; ++i) {
        const auto caps = ofObject(s, "link" + std::to_string(i), PrimitiveRole::Body);
        ASSERT_EQ(caps.size(), 1u) << i;
        ASSERT_EQ(caps[0]->kind, PrimitiveKind::Capsule);
        const auto& b = snap.bodies[i];
        EXPECT_NEAR((caps[0]->points[0] - b.jointLocation).norm(), 0, 1e-12);
        const Eigen::Vector3d end =
            i < 3 ? b.childJointLocations[0] : Eigen::Vector3d(b.jointLocation + 2 * (b.centerOfMass - b.jointLocation));
        EXPECT_NEAR((caps[0]->points[1] - end).norm(), 0, 1e-12) << i;
        EXPECT_NEAR(caps[0]->radius, 0.045 * 0.3, 1e-9);  // scaled to the 0.3 m links
    }
    // Joints: a sphere at each link's joint, owned by the link that moves there.
    const auto joint = ofObject(s, "link1", PrimitiveRole::Joint);
    ASSERT_EQ(joint.size(), 1u);
    EXPECT_EQ(joint[0]->kind, PrimitiveKind::Sphere);
    EXPECT_GT(joint[0]->radius, s.linkRadius);
}

TEST(Scene, ABodyWithoutExtentIsItsInertiaEllipsoid) {
    const auto snap = sinew::testing::threeLinkPendulum();
    const Scene s = buildScene(snap, RenderPreferences{});
    const auto base = ofObject(s, "base", PrimitiveRole::Body);
    ASSERT_EQ(base.size(), 1u);
    ASSERT_EQ(base[0]->kind, PrimitiveKind::Ellipsoid);
    // Solid sphere: I = 2/5 m r^2.
    const double r = std::sqrt(2.5 * 1.6755e-7 / 0.00418);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(base[0]->semiAxes[k], r, 1e-9);
}

TEST(Scene, MusclesAreLinesOrFusiformSolidsSizedByMaxForce) {
    auto snap = sinew::testing::threeLinkPendulum();
    RenderPreferences prefs;
    Scene s = buildScene(snap, prefs);
    auto m = ofObject(s, "MuscleLink12B", PrimitiveRole::Muscle);
    ASSERT_EQ(m.size(), 1u);
    EXPECT_EQ(m[0]->kind, PrimitiveKind::Polyline);
    EXPECT_FALSE(m[0]->lit);
    EXPECT_EQ(m[0]->points.size(), 3u);

    prefs.musclePathVisible = false;
    s = buildScene(snap, prefs);
    m = ofObject(s, "MuscleLink12B", PrimitiveRole::Muscle);
    ASSERT_EQ(m[0]->kind, PrimitiveKind::Tube);
    const double rMax = std::sqrt(80 / 225000.0 / kPi);  // area = MaxForce / specific tension
    const double biggest = *std::max_element(m[0]->radii.begin(), m[0]->radii.end());
    EXPECT_NEAR(biggest, rMax, 1e-3 * rMax);
    EXPECT_NEAR(m[0]->radii.front(), 0.12 * rMax, 1e-9);  // tapers to the ends
    EXPECT_NEAR(m[0]->radii.back(), 0.12 * rMax, 1e-9);
    EXPECT_NEAR((m[0]->points.front() - snap.muscles[7].path.front()).norm(), 0, 1e-12);
    EXPECT_NEAR((m[0]->points.back() - snap.muscles[7].path.back()).norm(), 0, 1e-12);

    snap.muscleSpecificTension = 4 * 225000;  // 4x the tension: half the radius
    s = buildScene(snap, prefs);
    m = ofObject(s, "MuscleLink12B", PrimitiveRole::Muscle);
    EXPECT_NEAR(*std::max_element(m[0]->radii.begin(), m[0]->radii.end()), rMax / 2, 1e-3 * rMax);
}

TEST(Scene, ColourRuleIsLinearAndClamped) {
    RenderPreferences p;
    p.muscleColor = {1, 0, 0};
    EXPECT_EQ(muscleDisplayColor(p, 1000, 1), (Color{1, 0, 0}));  // no saturation colour
    std::string e;
    ASSERT_TRUE(setPreference(p, "SaturatedForceColor", "0,1,1", &e));
    p.lowForceSaturation = 10;
    p.highForceSaturation = 50;
    EXPECT_EQ(muscleDisplayColor(p, 0, 0), (Color{1, 0, 0}));
    EXPECT_EQ(muscleDisplayColor(p, 10, 0), (Color{1, 0, 0}));
    const Color half = muscleDisplayColor(p, 30, 0);
    EXPECT_DOUBLE_EQ(half.r, 0.5);
    EXPECT_DOUBLE_EQ(half.g, 0.5);
    EXPECT_DOUBLE_EQ(muscleDisplayColor(p, 20, 0).r, 0.75);
    EXPECT_EQ(muscleDisplayColor(p, 50, 0), (Color{0, 1, 1}));
    EXPECT_EQ(muscleDisplayColor(p, 500, 0), (Color{0, 1, 1}));
    ASSERT_TRUE(setPreference(p, "SaturatedActivationColor", "0,0,1", &e));
    EXPECT_EQ(muscleDisplayColor(p, 500, 0), (Color{1, 0, 0}));
    EXPECT_DOUBLE_EQ(muscleDisplayColor(p, 500, 0.25).r, 0.75);
    EXPECT_DOUBLE_EQ(muscleDisplayColor(p, 500, 0.25).b, 0.25);
    EXPECT_EQ(muscleDisplayColor(p, 0, 1.5), (Color{0, 0, 1}));
    EXPECT_EQ(muscleDisplayColor(p, 0, -1), (Color{1, 0, 0}));
}

TEST(Scene, MusclePrimitivesCarryTheirColour) {
    const auto snap = sinew::testing::threeLinkPendulum();
    RenderPreferences p;
    std::string e;
    ASSERT_TRUE(setPreference(p, "SaturatedForceColor", "0,1,1", &e));
    ASSERT_TRUE(setPreference(p, "HighForceSaturation", "40", &e));
    const Scene s = buildScene(snap, p);
    for (const auto& m : snap.muscles) {
        const auto prims = ofObject(s, m.name, PrimitiveRole::Muscle);
        ASSERT_EQ(prims.size(), 1u);
        EXPECT_EQ(prims[0]->color, muscleDisplayColor(p, m.force, m.activation)) << m.name;
    }
    EXPECT_TRUE(s.legend.visible);
    EXPECT_EQ(s.legend.unit, "N");
    EXPECT_EQ(s.legend.high, 40);
}

TEST(Scene, HighlightMarksOnlyTheNamedObject) {
    const auto snap = sinew::testing::threeLinkPendulum();
    const Scene plain = buildScene(snap, RenderPreferences{});
    const Scene s = buildScene(snap, RenderPreferences{}, "musclelink2a");
    const int id = s.findObject("MuscleLink2A");
    int marked = 0;
    for (std::size_t i = 0; i < s.primitives.size(); ++i) {
        const Primitive& p = s.primitives[i];
        EXPECT_EQ(p.highlighted, p.object == id);
        if (p.highlighted) {
            ++marked;
            EXPECT_NE(p.color, plain.primitives[i].color);  // tinted
        } else {
            EXPECT_EQ(p.color, plain.primitives[i].color);
        }
    }
    EXPECT_EQ(marked, 1);
    const Scene body = buildScene(snap, RenderPreferences{}, "LINK2");
    EXPECT_EQ(std::count_if(body.primitives.begin(), body.primitives.end(),
                            [](const Primitive& p) { return p.highlighted; }),
              2);  // its capsule and its joint
}

TEST(Scene, GridOnTheGroundOrBelowTheModel) {
    RenderPreferences p;
    Scene s = buildScene(sinew::testing::threeLinkPendulum(), p);  // upright: stands on y = 0
    auto grid = std::find_if(s.primitives.begin(), s.primitives.end(),
                             [](const Primitive& q) { return q.role == PrimitiveRole::Grid; });
    ASSERT_NE(grid, s.primitives.end());
    for (const auto& q : grid->points) EXPECT_NEAR(q.y(), 0, 1e-12);

    auto hanging = sinew::testing::threeLinkPendulum(Eigen::Vector3d(3.14159265358979, 0.2, -0.1));
    s = buildScene(hanging, p);
    grid = std::find_if(s.primitives.begin(), s.primitives.end(),
                        [](const Primitive& q) { return q.role == PrimitiveRole::Grid; });
    ASSERT_NE(grid, s.primitives.end());
    EXPECT_LT(grid->points[0].y(), s.modelMin.y());
    EXPECT_GT(grid->points[0].y(), s.modelMin.y() - 0.1);

    p.showGrid = false;
    s = buildScene(hanging, p);
    EXPECT_TRUE(std::none_of(s.primitives.begin(), s.primitives.end(),
                             [](const Primitive& q) { return q.role == PrimitiveRole::Grid; }));
}

TEST(Scene, BodyFramesOnlyWhenAsked) {
    RenderPreferences p;
    auto count = [](const Scene& s) {
        return std::count_if(s.primitives.begin(), s.primitives.end(),
                             [](const Primitive& q) { return q.role == PrimitiveRole::BodyFrame; });
    };
    EXPECT_EQ(count(buildScene(sinew::testing::threeLinkPendulum(), p)), 0);
    p.showBodyFrames = true;
    const Scene s = buildScene(sinew::testing::threeLinkPendulum(), p);
    EXPECT_EQ(count(s), 4);
}

TEST(Scene, EmptyAndDegenerateSnapshotsDoNotBreak) {
    dynamics::Snapshot empty;
    const Scene s = buildScene(empty, RenderPreferences{});
    EXPECT_TRUE(s.objects.empty());
    EXPECT_TRUE((s.modelMax.array() > s.modelMin.array()).all());

    dynamics::Snapshot odd;
    dynamics::MuscleSnapshot m;
    m.name = "single";
    m.path = {Eigen::Vector3d::Zero()};  // fewer than two points: not drawn
    odd.muscles.push_back(m);
    m.name = "nan";
    m.path = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(std::nan(""))};
    odd.muscles.push_back(m);
    const Scene t = buildScene(odd, RenderPreferences{});
    EXPECT_EQ(t.objects.size(), 2u);
    for (const Primitive& p : t.primitives) EXPECT_NE(p.role, PrimitiveRole::Muscle);
}

}  // namespace
}  // namespace sinew::render
