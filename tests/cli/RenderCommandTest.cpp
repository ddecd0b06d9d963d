// `sinew render` as a user runs it: the PNG it writes, its options and its errors.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "CliRunner.h"

namespace fs = std::filesystem;

namespace {
fs::path tempDir() {
    fs::path dir = fs::temp_directory_path() / ("sinew-render-cli-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
}
// Width and height from a PNG's IHDR chunk.
std::pair<int, int> pngSize(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    unsigned char h[24] = {};
    in.read(reinterpret_cast<char*>(h), 24);
    auto be = [&](int o) { return (h[o] << 24) | (h[o + 1] << 16) | (h[o + 2] << 8) | h[o + 3]; };
    if (h[1] != 'P' || h[2] != 'N' || h[3] != 'G') return {0, 0};
    return {be(16), be(20)};
}
const std::string kPrefs = " --preferences /nonexistent/sinew-prefs.json";
}  // namespace

TEST(RenderCommand, WritesThePngAtTheAskedSize) {
    const fs::path out = tempDir() / "shot.png";
    const auto r = runSinew("render " + modelPath("three_link_pendulum_muscles.nmcb") +
                            " --set link1rz=20deg --set link2rz=20deg --set link3rz=20deg --equilibrate"
                            " --pref MuscleColor=1,0,0 --pref SaturatedForceColor=0,1,1"
                            " --pref HighForceSaturation=40 --width 640 --height 360 -o " +
                            out.string() + kPrefs);
    ASSERT_EQ(r.exitCode, 0) << r.out;
    EXPECT_EQ(pngSize(out), std::make_pair(640, 360));
}

TEST(RenderCommand, SameInputGivesTheSameBytes) {
    const fs::path a = tempDir() / "a.png", b = tempDir() / "b.png";
    const std::string args = "render " + modelPath("pendulum.nmcb") + " --view front --width 320 --height 240" + kPrefs + " -o ";
    ASSERT_EQ(runSinew(args + a.string()).exitCode, 0);
    ASSERT_EQ(runSinew(args + b.string()).exitCode, 0);
    std::ifstream fa(a, std::ios::binary), fb(b, std::ios::binary);
    const std::string sa((std::istreambuf_iterator<char>(fa)), {}), sb((std::istreambuf_iterator<char>(fb)), {});
    EXPECT_FALSE(sa.empty());
    EXPECT_EQ(sa, sb);
}

TEST(RenderCommand, BadOptionsAreUsageErrors) {
    const fs::path out = tempDir() / "x.png";
    const std::string base = "render " + modelPath("pendulum.nmcb") + kPrefs + " -o " + out.string();
    EXPECT_EQ(runSinew(base + " --pref NoSuchThing=1").exitCode, 2);
    EXPECT_EQ(runSinew(base + " --pref MuscleColor=red-ish").exitCode, 2);
    EXPECT_EQ(runSinew(base + " --view underneath").exitCode, 2);
    EXPECT_EQ(runSinew(base + " --width 0").exitCode, 2);
    EXPECT_EQ(runSinew("render " + modelPath("pendulum.nmcb")).exitCode, 2);  // no -o
    EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCommand, InfeasibleEquilibrationFailsAndWritesNothing) {
    // A muscle model whose muscles are far too weak to hold 20 degrees.
    const fs::path weak = tempDir() / "weak.nmcb", out = tempDir() / "weak.png";
    std::ifstream in(modelPath("three_link_pendulum_muscles.nmcb"));
    std::string text((std::istreambuf_iterator<char>(in)), {});
    for (size_t at; (at = text.find("<MaxForce>80</MaxForce>")) != std::string::npos;)
        text.replace(at, 23, "<MaxForce>0.01</MaxForce>");
    std::ofstream(weak) << text;
    const auto r = runSinew("render " + weak.string() + " --set link1rz=20deg --equilibrate" + kPrefs +
                            " -o " + out.string());
    EXPECT_EQ(r.exitCode, 1) << r.out;
    EXPECT_NE(r.out.find("infeasible"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out));
}

namespace {
std::string fileBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
}
const std::string kTutorialAt20 =
    " --set link1rz=20deg --set link2rz=20deg --set link3rz=20deg --equilibrate"
    " --width 480 --height 360";
}  // namespace

TEST(RenderCommand, ModeDrawsGhostsOfThatModeWithItsCaption) {
    const fs::path plain = tempDir() / "plain.png", one = tempDir() / "mode1.png",
                   two = tempDir() / "mode2.png";
    const std::string base =
        "render " + modelPath("three_link_pendulum_muscles.nmcb") + kTutorialAt20 + kPrefs;
    ASSERT_EQ(runSinew(base + " -o " + plain.string()).exitCode, 0);
    const auto r1 = runSinew(base + " --mode 1 -o " + one.string());
    ASSERT_EQ(r1.exitCode, 0) << r1.out;
    // The tutorial's fastest unstable mode, as the stability table gives it.
    EXPECT_NE(r1.out.find("Mode 1 of 6: UNM, lambda = 4.105 1/s, doubling time 0.1689 s"),
              std::string::npos)
        << r1.out;
    const auto r2 = runSinew(base + " --mode 2 --ghosts 6 --amplitude 10deg -o " + two.string());
    ASSERT_EQ(r2.exitCode, 0) << r2.out;
    EXPECT_NE(r2.out.find("Mode 2 of 6: UNM, lambda = 0.762 1/s, doubling time 0.9096 s"),
              std::string::npos)
        << r2.out;
    EXPECT_EQ(pngSize(one), std::make_pair(480, 360));
    const std::string a = fileBytes(plain), b = fileBytes(one), c = fileBytes(two);
    EXPECT_NE(a, b);
    EXPECT_NE(b, c);
}

TEST(RenderCommand, AModeThatIsNotInTheTableIsAnErrorAndWritesNothing) {
    const fs::path out = tempDir() / "nomode.png";
    const std::string base =
        "render " + modelPath("three_link_pendulum_muscles.nmcb") + kTutorialAt20 + kPrefs;
    const auto r = runSinew(base + " --mode 7 -o " + out.string());
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.out.find("--mode 7: there is no mode 7: the table has modes 1 to 6"),
              std::string::npos)
        << r.out;
    EXPECT_FALSE(fs::exists(out));
    const auto bad = runSinew(base + " --mode 1 --amplitude -3deg -o " + out.string());
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_NE(bad.out.find("--amplitude -3deg: expected a positive number"), std::string::npos)
        << bad.out;
    EXPECT_EQ(runSinew(base + " --mode 0 -o " + out.string()).exitCode, 2);
    EXPECT_FALSE(fs::exists(out));
}

// --time T: the picture at simulated time T, the push's arrow inside its pulse (0.5 s to
// 0.6 s) and not outside it; the same bytes at two times outside it (nothing else moves).
TEST(RenderCommand, TimeDrawsThePerturbationsActingThen) {
    auto bytes = [](const fs::path& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string((std::istreambuf_iterator<char>(in)), {});
    };
    const std::string args = "render " + modelPath("three_link_pendulum_push.nmcb") +
                             " --view front --width 320 --height 240" + kPrefs;
    std::string png[3];
    const char* times[3] = {"0.45", "0.55", "0.7"};
    for (int k = 0; k < 3; ++k) {
        const fs::path out = tempDir() / (std::string("t") + times[k] + ".png");
        const auto r = runSinew(args + " --time " + times[k] + " -o " + out.string());
        ASSERT_EQ(r.exitCode, 0) << r.out;
        png[k] = bytes(out);
        ASSERT_FALSE(png[k].empty());
    }
    EXPECT_NE(png[1], png[0]);
    EXPECT_EQ(png[2], png[0]);
    EXPECT_EQ(runSinew(args + " --time -1 -o " + (tempDir() / "bad.png").string()).exitCode, 2);
}

// OSMesa (and the LLVM it brings) is loaded when something is drawn, not by every command:
// linking it cost each command about 60 ms of start-up, three quarters of `sinew check`.
TEST(RenderCommand, OnlyCommandsThatDrawLoadOsMesa) {
    const std::string model = modelPath("three_link_pendulum_muscles.nmcb");
    auto libraries = [](const std::string& args) {
        ::setenv("LD_DEBUG", "files", 1);  // the dynamic loader lists what it opens
        const CliResult r = runSinew(args, Stderr::Separate);
        ::unsetenv("LD_DEBUG");
        EXPECT_EQ(r.exitCode, 0) << args << "\n" << r.out;
        return r.err;
    };
    for (const std::string& args :
         {"check " + model, "equilibrate " + model + " --set link1rz=20deg",
          "simulate " + model + " --duration 0.01"}) {
        const std::string loaded = libraries(args);
        EXPECT_NE(loaded.find("libSimTKsimbody"), std::string::npos) << args;  // it does list
        EXPECT_EQ(loaded.find("libOSMesa"), std::string::npos) << args;
    }
    const fs::path out = tempDir() / "osmesa.png";
    EXPECT_NE(libraries("render " + model + " --width 64 --height 48 -o " + out.string() + kPrefs)
                  .find("libOSMesa"),
              std::string::npos);
}
