// Writes example pictures when SINEW_RENDER_GALLERY names a folder (for looking at them);
// otherwise checks only that they render.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <cstdio>

#include "TestScenes.h"
#include "sinew/render/OffscreenRenderer.h"
#include "sinew/render/Png.h"

namespace sinew::render {
namespace {

void save(const Image& image, const std::string& name) {
    const char* folder = std::getenv("SINEW_RENDER_GALLERY");
    if (!folder || !*folder) return;
    std::string error;
    ASSERT_TRUE(writePng(image, std::string(folder) + "/" + name, &error)) << error;
}

TEST(Gallery, PendulumFigures) {
    OffscreenRenderer renderer;
    ASSERT_TRUE(renderer.valid()) << renderer.error();
    const auto snapshot = sinew::testing::threeLinkPendulum();

    RenderPreferences lines;
    std::string e;
    ASSERT_TRUE(setPreference(lines, "MuscleColor", "1,0,0", &e)) << e;
    ASSERT_TRUE(setPreference(lines, "SaturatedForceColor", "0,1,1", &e)) << e;
    ASSERT_TRUE(setPreference(lines, "HighForceSaturation", "40", &e)) << e;
    Scene scene = buildScene(snapshot, lines);
    Image image = renderer.render(scene, defaultCamera(scene), 1920, 1080);
    ASSERT_FALSE(image.empty()) << renderer.error();
    save(image, "pendulum-lines.png");
    image = renderer.render(scene, defaultCamera(scene), 3840, 2160);
    ASSERT_EQ(image.width, 3840);
    save(image, "pendulum-lines-4k.png");

    RenderPreferences solids = lines;
    ASSERT_TRUE(setPreference(solids, "MusclePathVisible", "false", &e)) << e;
    scene = buildScene(snapshot, solids);
    image = renderer.render(scene, defaultCamera(scene), 1920, 1080);
    save(image, "pendulum-fusiform.png");
    image = renderer.render(scene, namedView(scene, "front"), 1920, 1080);
    save(image, "pendulum-fusiform-front.png");

    RenderPreferences plain;
    plain.showBodyFrames = true;
    scene = buildScene(snapshot, plain, "MuscleLink12B");
    image = renderer.render(scene, namedView(scene, "front", 4.0 / 3.0), 800, 600);
    save(image, "pendulum-highlight.png");
    scene = buildScene(snapshot, solids, "link2");
    image = renderer.render(scene, namedView(scene, "top", 4.0 / 3.0), 800, 600);
    save(image, "pendulum-top.png");
    image = renderer.render(scene, namedView(scene, "side", 4.0 / 3.0), 800, 600);
    save(image, "pendulum-side.png");

    RenderPreferences activation;
    ASSERT_TRUE(setPreference(activation, "SaturatedActivationColor", "0.1,0.4,1", &e)) << e;
    ASSERT_TRUE(setPreference(activation, "MusclePathVisible", "false", &e)) << e;
    scene = buildScene(snapshot, activation);
    image = renderer.render(scene, defaultCamera(scene, 1.0), 512, 512);
    save(image, "pendulum-activation-small.png");
}

}  // namespace
}  // namespace sinew::render

namespace sinew::render {
namespace {

// Prints rough timings (no assertion: unit tests never assert on time).
TEST(Gallery, PrintsRenderTimings) {
    using Clock = std::chrono::steady_clock;
    OffscreenRenderer renderer;
    RenderPreferences prefs;
    prefs.musclePathVisible = false;
    std::string e;
    ASSERT_TRUE(setPreference(prefs, "SaturatedForceColor", "0,1,1", &e));
    const Scene scene = buildScene(sinew::testing::threeLinkPendulum(), prefs);
    const Camera camera = defaultCamera(scene);
    renderer.render(scene, camera, 64, 64);  // context and shader set-up
    const int frames = 5;
    double renderMs = 0, encodeMs = 0, pickMs = 0;
    std::size_t bytes = 0;
    for (int i = 0; i < frames; ++i) {
        const auto t0 = Clock::now();
        const Image image = renderer.render(scene, camera, 1920, 1080);
        const auto t1 = Clock::now();
        bytes = encodePng(image).size();
        const auto t2 = Clock::now();
        renderer.pick(scene, camera, 1920, 1080, 960, 540);
        const auto t3 = Clock::now();
        renderMs += std::chrono::duration<double, std::milli>(t1 - t0).count();
        encodeMs += std::chrono::duration<double, std::milli>(t2 - t1).count();
        pickMs += std::chrono::duration<double, std::milli>(t3 - t2).count();
    }
    std::printf("1920x1080: render %.0f ms, PNG encode %.0f ms (%zu bytes), pick %.1f ms\n",
                renderMs / frames, encodeMs / frames, bytes, pickMs / frames);
    for (int ss : {1, 2}) {
        RenderOptions o;
        o.supersampling = ss;
        const auto t0 = Clock::now();
        for (int i = 0; i < frames; ++i) renderer.render(scene, camera, 1920, 1080, o);
        std::printf("1920x1080 at %dx%d samples: %.0f ms\n", ss, ss,
                    std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / frames);
    }
}

}  // namespace
}  // namespace sinew::render
