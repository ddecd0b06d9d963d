// The heat map's colours, marks and layout checked in its pixels.
#include <gtest/gtest.h>

#include <cmath>

#include "sinew/render/HeatMap.h"

using namespace sinew::render;

namespace {

Color pixel(const Image& im, int x, int y) {
    const std::uint8_t* p = im.at(x, y);
    return {p[0] / 255.0, p[1] / 255.0, p[2] / 255.0};
}

// A 3 x 2 grid: below 0 (blue), 0 (white), above 0 (red); an infeasible and a missing cell.
HeatMap sample() {
    HeatMap m;
    m.title = "t";
    m.xLabel = "a (deg)";
    m.yLabel = "b (deg)";
    m.valueLabel = "max Re (1/s)";
    m.x = {-10, 0, 10};
    m.y = {0, 5};
    m.values = {-4, 0, 4, 0, 0, 0};
    m.cells = {HeatCell::Value,      HeatCell::Value,   HeatCell::Value,
               HeatCell::Infeasible, HeatCell::Missing, HeatCell::Value};
    return m;
}

}  // namespace

TEST(HeatMap, DivergingScaleIsBlueWhiteRedAndClamped) {
    const Color w = divergingColor(0, 1), b = divergingColor(-1, 1), r = divergingColor(1, 1);
    EXPECT_GT(w.r, 0.9);
    EXPECT_GT(w.g, 0.9);
    EXPECT_GT(w.b, 0.9);
    EXPECT_GT(b.b, b.r + 0.3);
    EXPECT_GT(r.r, r.b + 0.3);
    EXPECT_EQ(divergingColor(-50, 1), b);
    EXPECT_EQ(divergingColor(50, 1), r);
    EXPECT_EQ(divergingColor(NAN, 1), w);
}

TEST(HeatMap, CellsTakeTheirColoursAndTheMarksDiffer) {
    const Image im = drawHeatMap(sample(), 600, 400);
    ASSERT_EQ(im.width, 600);
    ASSERT_EQ(im.height, 400);
    // Find the plot area: the frame is grey; sample each cell's colour at its centre by
    // scanning the middle of the lower row for the blue cell's run of pixels.
    int blueX = -1, redX = -1, y = -1;
    for (int yy = im.height - 1; yy > 0 && y < 0; --yy)
        for (int x = 0; x < im.width; ++x) {
            const Color c = pixel(im, x, yy);
            if (c.b > c.r + 0.3 && c.b > 0.5) {
                y = yy - 10;  // well inside the lower row
                break;
            }
        }
    ASSERT_GT(y, 0) << "no blue cell";
    for (int x = 0; x < im.width; ++x) {
        const Color c = pixel(im, x, y);
        if (blueX < 0 && c.b > c.r + 0.3) blueX = x;
        if (c.r > c.b + 0.3 && c.r > 0.5) redX = x;
    }
    ASSERT_GE(blueX, 0);
    ASSERT_GT(redX, blueX);  // -4 on the left, +4 on the right of the lower row
    // The cell with value 0 between them is white.
    const Color mid = pixel(im, (blueX + redX) / 2, y);
    EXPECT_GT(mid.r, 0.9);
    EXPECT_GT(mid.b, 0.9);
    // The upper row: the infeasible cell (top-left, above the blue one) is grey with its
    // darker cross; the missing cell (top-middle) is the paper's white.
    int greyCount = 0, dark = 0;
    for (int yy = 0; yy < y; ++yy) {
        const Color c = pixel(im, blueX + 5, yy);
        if (std::abs(c.r - 0.45) < 0.02 && std::abs(c.b - 0.47) < 0.02) ++greyCount;
        if (std::abs(c.r - 0.25) < 0.02 && std::abs(c.b - 0.27) < 0.02) ++dark;
    }
    EXPECT_GT(greyCount, 20);
    EXPECT_GT(dark, 0);
}

TEST(HeatMap, SizesThatDoNotAgreeGiveNoPicture) {
    HeatMap m = sample();
    m.values.pop_back();
    EXPECT_TRUE(drawHeatMap(m, 600, 400).empty());
    m = sample();
    m.x.clear();
    EXPECT_TRUE(drawHeatMap(m, 600, 400).empty());
    // Tiny sizes are raised to the minimum instead of failing.
    const Image small = drawHeatMap(sample(), 10, 10);
    EXPECT_EQ(small.width, 200);
    EXPECT_EQ(small.height, 150);
}

TEST(HeatMap, TwoSlopesShowSmallNegativeValuesBesideLargePositiveOnes) {
    // -1 and +10: the negative side spans to -1, so that cell is the scale's full blue.
    HeatMap m = sample();
    m.x = {0, 1};
    m.y = {0};
    m.values = {-1, 10};
    m.cells = {HeatCell::Value, HeatCell::Value};
    const Image im = drawHeatMap(m, 600, 400);
    const Color blue = divergingColor(-1, 1), red = divergingColor(1, 1);
    auto count = [&](const Color& c) {
        int n = 0;
        for (int y = 0; y < im.height; ++y)
            for (int x = 0; x < im.width; ++x) {
                const std::uint8_t* p = im.at(x, y);
                n += p[0] == toByte(c.r) && p[1] == toByte(c.g) && p[2] == toByte(c.b);
            }
        return n;
    };
    EXPECT_GT(count(blue), 10000);  // the -1 cell (and the bar's end)
    EXPECT_GT(count(red), 10000);   // the +10 cell
}

TEST(HeatMap, LayoutFindsEachCellWhereItIsDrawnInTheScalesColour) {
    // -1 and +10 on two slopes: each Value cell's centre pixel is heatMapColor of its value,
    // and cellAt names the cell back; outside the plot is -1.
    HeatMap m = sample();
    m.values = {-1, 0.5, 10, 0, 0, -0.25};
    const Image im = drawHeatMap(m, 640, 420);
    const HeatMapLayout l = layoutHeatMap(m, 640, 420);
    ASSERT_TRUE(l.valid);
    EXPECT_EQ(l.columns, 3u);
    EXPECT_EQ(l.rows, 2u);
    for (std::size_t k = 0; k < m.values.size(); ++k) {
        const double x = l.centreX(k), y = l.centreY(k);
        EXPECT_EQ(l.cellAt(x, y), static_cast<long>(k));
        if (m.cells[k] != HeatCell::Value) continue;
        const Color want = heatMapColor(m, m.values[k]);
        const std::uint8_t* p = im.at(static_cast<int>(x), static_cast<int>(y));
        EXPECT_EQ(p[0], toByte(want.r)) << k;
        EXPECT_EQ(p[1], toByte(want.g)) << k;
        EXPECT_EQ(p[2], toByte(want.b)) << k;
    }
    EXPECT_EQ(heatMapColor(m, -1), divergingColor(-1, 1));  // the blue end at the most negative
    EXPECT_EQ(heatMapColor(m, 10), divergingColor(1, 1));   // the red end at the largest
    EXPECT_EQ(l.cellAt(1, 1), -1);
    EXPECT_EQ(l.cellAt(l.right + 5, l.centreY(0)), -1);
    // The first row is at the bottom.
    EXPECT_GT(l.centreY(0), l.centreY(3));
    m.values.pop_back();
    EXPECT_FALSE(layoutHeatMap(m, 640, 420).valid);
}
