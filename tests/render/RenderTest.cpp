#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "TestScenes.h"
#include "sinew/render/MuscleColoring.h"
#include "sinew/render/OffscreenRenderer.h"
#include "sinew/render/Png.h"

namespace sinew::render {
namespace {

using sinew::testing::near;

OffscreenRenderer& renderer() {
    static OffscreenRenderer r;
    return r;
}

class Render : public ::testing::Test {
protected:
    void SetUp() override { ASSERT_TRUE(renderer().valid()) << renderer().error(); }
};

RenderPreferences plainPrefs() {
    RenderPreferences p;
    p.showGrid = false;
    p.muscleColor = {1, 0, 0};
    p.backgroundColor = {0.96, 0.96, 0.96};
    return p;
}

// Pixel coordinates (column, row) of a world point.
std::pair<int, int> pixelOf(const Camera& c, int w, int h, const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = c.project(p, w, h);
    return {static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y()))};
}

bool isBackground(const std::uint8_t* p, const Color& bg, int tolerance = 0) {
    return near(p, toByte(bg.r), toByte(bg.g), toByte(bg.b), tolerance);
}

TEST_F(Render, SizeAndFormat) {
    const Scene s = buildScene(sinew::testing::threeLinkPendulum(), RenderPreferences{});
    const Image image = renderer().render(s, defaultCamera(s, 320.0 / 200), 320, 200);
    ASSERT_EQ(image.width, 320);
    ASSERT_EQ(image.height, 200);
    ASSERT_EQ(image.pixels.size(), 320u * 200u * 4u);
    for (std::size_t i = 3; i < image.pixels.size(); i += 4) ASSERT_EQ(image.pixels[i], 255);
    EXPECT_TRUE(renderer().error().empty());
    // Odd sizes and every supersampling factor.
    for (int ss = 1; ss <= 4; ++ss) {
        RenderOptions o;
        o.supersampling = ss;
        const Image odd = renderer().render(s, defaultCamera(s), 97, 61, o);
        EXPECT_EQ(odd.width, 97);
        EXPECT_EQ(odd.height, 61);
    }
    EXPECT_TRUE(renderer().render(s, defaultCamera(s), 0, 10).empty());
    EXPECT_FALSE(renderer().error().empty());
    EXPECT_TRUE(renderer().render(s, defaultCamera(s), 10, OffscreenRenderer::kMaxImageSize + 1).empty());
}

TEST_F(Render, SameSceneGivesIdenticalBytes) {
    RenderPreferences p;
    p.musclePathVisible = false;
    std::string e;
    ASSERT_TRUE(setPreference(p, "SaturatedForceColor", "0,1,1", &e));
    const Scene s = buildScene(sinew::testing::threeLinkPendulum(), p, "link2");
    const Camera c = defaultCamera(s);
    const Image a = renderer().render(s, c, 640, 360);
    const Image b = renderer().render(s, c, 640, 360);
    ASSERT_FALSE(a.empty());
    EXPECT_EQ(a.pixels, b.pixels);
    OffscreenRenderer other;  // a second context too
    EXPECT_EQ(other.render(s, c, 640, 360).pixels, a.pixels);
}

TEST_F(Render, BackgroundFarFromTheModel) {
    for (const Color bg : {Color{0.96, 0.96, 0.96}, Color{0.2, 0.3, 0.4}}) {
        RenderPreferences p;
        p.backgroundColor = bg;
        const Scene s = buildScene(sinew::testing::threeLinkPendulum(), p);
        const Image image = renderer().render(s, namedView(s, "front"), 480, 270);
        for (int y = 0; y < 40; ++y)
            for (int x = 0; x < 40; ++x)
                ASSERT_TRUE(isBackground(image.at(x, y), bg, 1))  // GL's own rounding of 0..1
                    << x << "," << y << ": " << int(image.at(x, y)[0]) << "," << int(image.at(x, y)[1]) << "," << int(image.at(x, y)[2]);
        for (int y = 0; y < 40; ++y)
            for (int x = 440; x < 480; ++x) ASSERT_TRUE(isBackground(image.at(x, y), bg, 1)) << x << "," << y;
        // And the model is there: the centre is not background.
        int model = 0;
        for (int y = 0; y < 270; ++y)
            if (!isBackground(image.at(240, y), bg, 8)) ++model;
        EXPECT_GT(model, 20);
    }
}

// Thick unlit lines: on their centre the pixel is exactly the rule's colour.
void expectLineColours(const std::vector<double>& forces, const std::vector<double>& activations,
                       const RenderPreferences& prefs) {
    auto snap = sinew::testing::verticalMuscles(std::vector<double>(forces.size(), 80), forces);
    for (std::size_t i = 0; i < activations.size(); ++i) snap.muscles[i].activation = activations[i];
    RenderPreferences p = prefs;
    p.muscleLineWidth = 24;
    p.showLegend = false;
    const Scene s = buildScene(snap, p);
    const int w = 640, h = 360;
    const Camera c = namedView(s, "front", static_cast<double>(w) / h);
    const Image image = renderer().render(s, c, w, h);
    ASSERT_FALSE(image.empty());
    for (std::size_t i = 0; i < snap.muscles.size(); ++i) {
        const auto& m = snap.muscles[i];
        const Color want = muscleDisplayColor(p, m.force, m.activation);
        for (double t : {0.3, 0.5, 0.7}) {
            const auto [x, y] = pixelOf(c, w, h, m.path[0] + t * (m.path[1] - m.path[0]));
            EXPECT_TRUE(near(image.at(x, y), toByte(want.r), toByte(want.g), toByte(want.b), 1))
                << m.name << " force " << m.force << " activation " << m.activation << ": got "
                << int(image.at(x, y)[0]) << "," << int(image.at(x, y)[1]) << "," << int(image.at(x, y)[2])
                << " want " << int(toByte(want.r)) << "," << int(toByte(want.g)) << "," << int(toByte(want.b));
        }
    }
}

TEST_F(Render, MuscleColourFollowsForce) {
    RenderPreferences p = plainPrefs();
    std::string e;
    ASSERT_TRUE(setPreference(p, "SaturatedForceColor", "0,1,1", &e));
    p.lowForceSaturation = 10;
    p.highForceSaturation = 50;
    // below Low, a quarter, half, High, above High
    expectLineColours({0, 20, 30, 50, 90}, {}, p);
    // The half-way muscle is mid grey (0.5, 0.5, 0.5 -> 128).
    EXPECT_EQ(toByte(muscleDisplayColor(p, 30, 0).g), 128);
}

TEST_F(Render, MuscleColourFollowsActivation) {
    RenderPreferences p = plainPrefs();
    std::string e;
    ASSERT_TRUE(setPreference(p, "SaturatedActivationColor", "0,0,1", &e));
    expectLineColours({500, 500, 500, 500}, {0, 0.25, 1, 1.5}, p);
}

TEST_F(Render, MuscleColourWithoutSaturationIsMuscleColor) {
    RenderPreferences p = plainPrefs();
    p.muscleColor = {0.8, 0.1, 0.1};
    expectLineColours({0, 40, 1000}, {0, 0.5, 1}, p);
}

// Width in pixels of the non-background run around column `x` on row `y`.
int runWidth(const Image& image, int x, int y, const Color& bg) {
    int left = x, right = x;
    while (left > 0 && !isBackground(image.at(left - 1, y), bg, 60)) --left;
    while (right + 1 < image.width && !isBackground(image.at(right + 1, y), bg, 60)) ++right;
    return right - left + 1;
}

TEST_F(Render, FusiformWidthGrowsAsTheSquareRootOfMaxForce) {
    const auto snap = sinew::testing::verticalMuscles({100, 400});
    RenderPreferences p = plainPrefs();
    p.musclePathVisible = false;
    const Scene s = buildScene(snap, p);
    const int w = 1200, h = 900;
    const Camera c = namedView(s, "front", static_cast<double>(w) / h);
    const Image image = renderer().render(s, c, w, h);
    int widths[2];
    for (int i = 0; i < 2; ++i) {
        const auto& m = snap.muscles[i];
        const Eigen::Vector3d mid = 0.5 * (m.path[0] + m.path[1]);
        const auto [x, y] = pixelOf(c, w, h, mid);
        widths[i] = runWidth(image, x, y, p.backgroundColor);
        // On screen: the projected diameter 2 sqrt(F / (pi sigma)), within a pixel or two.
        const double r = std::sqrt(m.maxForce / 225000.0 / 3.14159265358979);
        const double expected = c.project(mid + Eigen::Vector3d(r, 0, 0), w, h).x() -
                                c.project(mid - Eigen::Vector3d(r, 0, 0), w, h).x();
        EXPECT_NEAR(widths[i], expected, 2.0) << m.name;
    }
    EXPECT_GT(widths[0], 20);
    EXPECT_NEAR(static_cast<double>(widths[1]) / widths[0], 2.0, 2.0 * 0.04);
}

TEST_F(Render, LegendWhenASaturationColourIsActive) {
    // Muscles in the middle only; the legend sits in the top-right corner.
    const auto snap = sinew::testing::verticalMuscles({80, 80}, {5, 70});
    const int w = 800, h = 450;
    auto countColour = [&](const Image& image, const Color& c) {
        int n = 0;
        for (int y = 0; y < h / 2; ++y)
            for (int x = w * 7 / 10; x < w; ++x)
                if (near(image.at(x, y), toByte(c.r), toByte(c.g), toByte(c.b), 3)) ++n;
        return n;
    };
    // Every stop of the ramp appears (the ramp is one colour per row, a few pixels wide).
    auto hasRamp = [&](const Image& image, const Color& lo, const Color& hi) {
        for (double t : {0.0, 0.25, 0.5, 0.75, 1.0})
            if (countColour(image, lerp(lo, hi, t)) < 5) return false;
        return true;
    };
    auto countInk = [&](const Image& image) {
        int n = 0;
        for (int y = 0; y < h / 2; ++y)
            for (int x = w * 7 / 10; x < w; ++x)
                if (image.at(x, y)[0] < 80 && image.at(x, y)[1] < 80 && image.at(x, y)[2] < 80) ++n;
        return n;
    };
    RenderPreferences p = plainPrefs();
    std::string e;
    ASSERT_TRUE(setPreference(p, "SaturatedForceColor", "0,1,1", &e));
    Scene s = buildScene(snap, p);
    Camera c = namedView(s, "front", 0.5);  // model narrow in the middle
    Image image = renderer().render(s, c, w, h);
    EXPECT_TRUE(hasRamp(image, p.muscleColor, p.saturatedForceColor.color));
    EXPECT_GT(countInk(image), 30);  // text

    RenderOptions noLegend;
    noLegend.drawLegend = false;
    const Image without = renderer().render(s, c, w, h, noLegend);
    EXPECT_EQ(countColour(without, p.saturatedForceColor.color), 0);
    EXPECT_EQ(countInk(without), 0);

    ASSERT_TRUE(setPreference(p, "ShowLegend", "false", &e));
    s = buildScene(snap, p);
    EXPECT_EQ(renderer().render(s, c, w, h).pixels, without.pixels);

    RenderPreferences plain = plainPrefs();  // no saturation colour: no legend
    s = buildScene(snap, plain);
    image = renderer().render(s, c, w, h);
    EXPECT_EQ(countColour(image, p.muscleColor), 0);
    EXPECT_EQ(countInk(image), 0);

    RenderPreferences act = plainPrefs();
    ASSERT_TRUE(setPreference(act, "SaturatedActivationColor", "0,0,1", &e));
    s = buildScene(snap, act);
    image = renderer().render(s, c, w, h);
    EXPECT_TRUE(hasRamp(image, act.muscleColor, act.saturatedActivationColor.color));
    EXPECT_GT(countInk(image), 30);
}

TEST_F(Render, PickReturnsTheNameUnderAPixel) {
    const auto snap = sinew::testing::threeLinkPendulum();
    RenderPreferences p;
    const Scene s = buildScene(snap, p);
    const int w = 800, h = 600;
    const Camera c = namedView(s, "front", static_cast<double>(w) / h);
    // The top of link 3 is clear of muscles.
    const auto& l3 = snap.bodies[3];
    const Eigen::Vector3d top = l3.jointLocation + 1.8 * (l3.centerOfMass - l3.jointLocation);
    auto [x, y] = pixelOf(c, w, h, top);
    EXPECT_EQ(renderer().pick(s, c, w, h, x, y), "link3");
    EXPECT_EQ(renderer().pick(s, c, w, h, 5, 5), "");
    EXPECT_EQ(renderer().pick(s, c, w, h, -1, 5), "");
    EXPECT_EQ(renderer().pick(s, c, w, h, w, 5), "");

    // A muscle off to the side, thick.
    const auto lone = sinew::testing::verticalMuscles({80, 80});
    RenderPreferences q = plainPrefs();
    q.muscleLineWidth = 10;
    const Scene t = buildScene(lone, q, "muscle1");
    const Camera ct = namedView(t, "front", static_cast<double>(w) / h);
    std::tie(x, y) = pixelOf(ct, w, h, 0.5 * (lone.muscles[1].path[0] + lone.muscles[1].path[1]));
    EXPECT_EQ(renderer().pick(t, ct, w, h, x, y), "muscle1");
    EXPECT_EQ(renderer().pick(t, ct, w, h, x + 20, y), "");

    // The single-pixel pick agrees with the full id image everywhere we look.
    const std::vector<int> ids = renderer().objectIds(s, c, w, h);
    ASSERT_EQ(ids.size(), static_cast<std::size_t>(w * h));
    int hits = 0;
    for (int yy = 0; yy < h; yy += 23)
        for (int xx = 0; xx < w; xx += 17) {
            const int id = ids[yy * w + xx];
            if (id >= 0) ++hits;
            ASSERT_EQ(renderer().pickObject(s, c, w, h, xx, yy), id) << xx << "," << yy;
        }
    EXPECT_GT(hits, 10);
}

TEST_F(Render, HighlightDrawsAnOutline) {
    const auto snap = sinew::testing::verticalMuscles({80, 80});
    RenderPreferences p = plainPrefs();
    p.muscleLineWidth = 10;
    const int w = 400, h = 300;
    auto orange = [&](const Image& image) {
        int n = 0;
        for (std::size_t i = 0; i < image.pixels.size(); i += 4)
            if (near(&image.pixels[i], 255, 184, 0, 3)) ++n;
        return n;
    };
    const Scene plain = buildScene(snap, p);
    const Camera c = namedView(plain, "front", static_cast<double>(w) / h);
    EXPECT_EQ(orange(renderer().render(plain, c, w, h)), 0);
    const Scene marked = buildScene(snap, p, "muscle0");
    const Image image = renderer().render(marked, c, w, h);
    EXPECT_GT(orange(image), 200);
    // Only around muscle0 (left half).
    for (int y = 0; y < h; ++y)
        for (int x = w / 2; x < w; ++x) ASSERT_FALSE(near(image.at(x, y), 255, 184, 0, 3));
}

TEST_F(Render, GhostsAreTranslucentAndUnpickable) {
    const RenderPreferences p = plainPrefs();
    Scene s = buildScene(sinew::testing::threeLinkPendulum(Eigen::Vector3d(0, 0, 0)), p);
    const auto bent = sinew::testing::threeLinkPendulum(Eigen::Vector3d(0.6, 0.3, 0.3));
    addGhost(s, buildScene(bent, p), 0.3, {0, 0, 1});
    const int w = 400, h = 400;
    const Camera c = namedView(s, "front", 1.0);
    // The ghost's top link leans right, clear of the upright solid model.
    const auto& l3 = bent.bodies[3];
    const auto [x, y] =
        pixelOf(c, w, h, l3.jointLocation + 0.9 * (l3.centerOfMass - l3.jointLocation));
    const Image image = renderer().render(s, c, w, h);
    const std::uint8_t* px = image.at(x, y);
    // Blue over the light background at 30 %: neither the background nor an opaque blue.
    EXPECT_FALSE(isBackground(px, p.backgroundColor, 8));
    EXPECT_GT(px[0], 140);
    EXPECT_LT(px[0], 220);
    EXPECT_GT(px[2], px[0] + 5);
    EXPECT_EQ(renderer().pick(s, c, w, h, x, y), "");
    // Opaque, the same ghost hides the background.
    Scene solid = buildScene(sinew::testing::threeLinkPendulum(Eigen::Vector3d(0, 0, 0)), p);
    addGhost(solid, buildScene(bent, p), 1.0, {0, 0, 1});
    EXPECT_LT(renderer().render(solid, c, w, h).at(x, y)[0], 60);
}

TEST_F(Render, CaptionIsDrawnTopLeft) {
    const Scene s = buildScene(sinew::testing::threeLinkPendulum(), plainPrefs());
    const Camera c = namedView(s, "front", 1.0);
    RenderOptions o;
    const Image plain = renderer().render(s, c, 300, 300, o);
    o.caption = "Mode 1 of 6: UNM";
    const Image captioned = renderer().render(s, c, 300, 300, o);
    int changedLeft = 0, changedRight = 0;
    for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 300; ++x)
            if (!near(plain.at(x, y), captioned.at(x, y)[0], captioned.at(x, y)[1],
                      captioned.at(x, y)[2], 0))
                ++(x < 150 ? changedLeft : changedRight);
    EXPECT_GT(changedLeft, 500);
    EXPECT_EQ(changedRight, 0);
}

TEST_F(Render, UltraHdRendersInTilesWithoutSeams) {
    const int w = 3840, h = 2160;
    auto snap = sinew::testing::verticalMuscles({80}, {40});
    snap.muscles[0].path = {Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 1, 0)};
    RenderPreferences p = plainPrefs();
    std::string e;
    ASSERT_TRUE(setPreference(p, "SaturatedForceColor", "0,1,1", &e));
    p.muscleLineWidth = 12;
    p.showLegend = false;
    const Scene s = buildScene(snap, p);
    Camera c = namedView(s, "front", static_cast<double>(w) / h);
    c.distance *= 0.6;  // the muscle runs off the top and bottom of the picture
    const Image image = renderer().render(s, c, w, h);
    ASSERT_EQ(image.width, w);
    ASSERT_EQ(image.height, h);
    const Color want = muscleDisplayColor(p, 40, 0);
    const auto [x, y0] = pixelOf(c, w, h, Eigen::Vector3d::Zero());
    for (int y = 0; y < h; ++y)  // every row, across the tile boundaries
        ASSERT_TRUE(near(image.at(x, y), toByte(want.r), toByte(want.g), toByte(want.b), 1)) << "row " << y;
    for (int y = 0; y < h; y += 3)
        ASSERT_TRUE(isBackground(image.at(x - 40, y), p.backgroundColor, 1)) << "row " << y;
    const Image big =
        renderer().render(buildScene(sinew::testing::threeLinkPendulum(), RenderPreferences{}),
                          defaultCamera(s), w, h);
    EXPECT_EQ(big.width, w);
    (void)y0;
}

TEST_F(Render, PngRoundTripOfARender) {
    const Scene s = buildScene(sinew::testing::threeLinkPendulum(), RenderPreferences{});
    const Image image = renderer().render(s, defaultCamera(s), 300, 200);
    const std::string path = ::testing::TempDir() + "sinew-render-roundtrip.png";
    std::string e;
    ASSERT_TRUE(writePng(image, path, &e)) << e;
    Image back;
    ASSERT_TRUE(readPng(path, back, &e)) << e;
    EXPECT_EQ(back.width, image.width);
    EXPECT_EQ(back.height, image.height);
    EXPECT_EQ(back.pixels, image.pixels);
    std::remove(path.c_str());
}

}  // namespace
}  // namespace sinew::render
