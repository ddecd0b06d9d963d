// The renderer's memory stays put when the picture size changes back and forth, as the GUI's
// fast (one sample) and full-quality (supersampled) frames do during every simulation run:
// Mesa's OSMesa keeps a framebuffer per size a context was bound at (issue 13: 20 MB a run).
#include <gtest/gtest.h>
#include <malloc.h>

#include "TestScenes.h"
#include "sinew/render/OffscreenRenderer.h"

namespace sinew::render {
namespace {

std::size_t heapInUse() {
    const struct mallinfo2 m = mallinfo2();
    return m.uordblks + m.hblkhd;  // small blocks and mmapped ones
}

TEST(RendererMemory, AlternatingSizesDoNotGrowTheHeap) {
    OffscreenRenderer renderer;
    ASSERT_TRUE(renderer.valid()) << renderer.error();
    const Scene scene = buildScene(sinew::testing::threeLinkPendulum(), RenderPreferences{});
    const Camera camera = defaultCamera(scene, 4.0 / 3.0);
    RenderOptions fast, full;
    fast.supersampling = 1;
    full.supersampling = 3;
    auto frames = [&](int pairs) {
        for (int i = 0; i < pairs; ++i) {
            ASSERT_FALSE(renderer.render(scene, camera, 640, 480, fast).empty())
                << renderer.error();
            ASSERT_FALSE(renderer.render(scene, camera, 640, 480, full).empty())
                << renderer.error();
            ASSERT_FALSE(renderer.render(scene, camera, 320, 200, full).empty())
                << renderer.error();
        }
    };
    frames(2);
    const std::size_t before = heapInUse();
    frames(20);
    const std::size_t after = heapInUse();
    // Each leaked framebuffer of a 1920 x 1440 picture would be 20 MB; allow 2 MB of noise.
    EXPECT_LT(after, before + (2u << 20))
        << "heap grew from " << before << " to " << after << " bytes";
}

}  // namespace
}  // namespace sinew::render
