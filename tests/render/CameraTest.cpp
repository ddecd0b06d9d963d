#include <gtest/gtest.h>

#include "TestScenes.h"
#include "sinew/render/Camera.h"
#include "sinew/render/Scene.h"

namespace sinew::render {
namespace {

void expectVector(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    EXPECT_NEAR((a - b).norm(), 0, 1e-12) << a.transpose() << " vs " << b.transpose();
}

TEST(Camera, NamedViews) {
    const Scene s = buildScene(sinew::testing::threeLinkPendulum(), RenderPreferences{});
    bool ok = false;
    const Camera front = namedView(s, "Front", 16.0 / 9.0, &ok);
    EXPECT_TRUE(ok);
    expectVector(-front.backward(), {0, 0, -1});  // looks along -Z at the XY plane
    expectVector(front.right(), {1, 0, 0});
    expectVector(front.up(), {0, 1, 0});
    const Camera side = namedView(s, "side");
    expectVector(-side.backward(), {-1, 0, 0});
    const Camera top = namedView(s, "TOP");
    expectVector(-top.backward(), {0, -1, 0});
    expectVector(top.up(), {0, 0, -1});
    namedView(s, "diagonal", 1.0, &ok);
    EXPECT_FALSE(ok);
}

TEST(Camera, ProjectionPutsTheTargetInTheMiddleAndPanMovesIt) {
    Camera c;
    c.target = {0.1, 0.2, 0.3};
    c.distance = 2;
    c.azimuthDegrees = 30;
    c.elevationDegrees = 20;
    const Eigen::Vector3d p = c.project(c.target, 640, 480);
    EXPECT_NEAR(p.x(), 320, 1e-9);
    EXPECT_NEAR(p.y(), 240, 1e-9);
    EXPECT_NEAR(p.z(), 2, 1e-9);
    const Eigen::Vector3d above = c.project(c.target + 0.1 * c.up(), 640, 480);
    EXPECT_LT(above.y(), 240);  // y grows downwards
    c.pan = {0.05, 0};
    EXPECT_LT(c.project(c.target, 640, 480).x(), 320);  // camera moved right, model left
}

TEST(Camera, DefaultAndNamedViewsFrameTheWholeModel) {
    const Scene s = buildScene(sinew::testing::threeLinkPendulum(), RenderPreferences{});
    for (double aspect : {16.0 / 9.0, 1.0, 0.5})
        for (const char* view : {"default", "front", "side", "top"}) {
            const int h = 600, w = static_cast<int>(h * aspect);
            const Camera c = namedView(s, view, aspect);
            double minX = 1e9, maxX = -1e9, minY = 1e9, maxY = -1e9;
            for (int k = 0; k < 8; ++k) {
                const Eigen::Vector3d corner(k & 1 ? s.modelMax.x() : s.modelMin.x(),
                                             k & 2 ? s.modelMax.y() : s.modelMin.y(),
                                             k & 4 ? s.modelMax.z() : s.modelMin.z());
                const Eigen::Vector3d p = c.project(corner, w, h);
                EXPECT_GT(p.z(), 0) << view;
                minX = std::min(minX, p.x()), maxX = std::max(maxX, p.x());
                minY = std::min(minY, p.y()), maxY = std::max(maxY, p.y());
            }
            EXPECT_GE(minX, 0) << view << " " << aspect;
            EXPECT_LE(maxX, w) << view << " " << aspect;
            EXPECT_GE(minY, 0) << view << " " << aspect;
            EXPECT_LE(maxY, h) << view << " " << aspect;
            // ...and, seen across the swing plane, fills a good part of the picture.
            if (std::string(view) == "front" || std::string(view) == "default") {
                EXPECT_GT(std::max((maxX - minX) / w, (maxY - minY) / h), 0.3) << view << " " << aspect;
            }
        }
}

}  // namespace
}  // namespace sinew::render
