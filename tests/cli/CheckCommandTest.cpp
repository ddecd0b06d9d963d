// `sinew check` and `sinew save` as a user runs them: exit codes, summaries, JSON, and
// inputs that must neither crash nor hang it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "CliRunner.h"

namespace fs = std::filesystem;

namespace {
fs::path tempDir() {
    fs::path dir = fs::temp_directory_path() / ("sinew-cli-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
}
}  // namespace

TEST(CheckCommand, EveryShippedModelPasses) {
    int count = 0;
    for (const auto& entry : fs::directory_iterator(SINEW_MODELS)) {
        if (entry.path().extension() != ".nmcb") continue;
        ++count;
        const auto r = runSinew("check " + entry.path().string());
        EXPECT_EQ(r.exitCode, 0) << r.out;
        EXPECT_EQ(r.out.find("error"), std::string::npos) << r.out;
    }
    EXPECT_GE(count, 3);
}

TEST(CheckCommand, SummaryOfTheTenMuscleModel) {
    const auto r = runSinew("check " + modelPath("three_link_pendulum_muscles.nmcb"));
    ASSERT_EQ(r.exitCode, 0) << r.out;
    EXPECT_NE(r.out.find("bodies:   4"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("dofs:     9 (3 unlocked, 6 locked)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("muscles:  10"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("neurons:  10"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("splines:  3"), std::string::npos) << r.out;
}

TEST(CheckCommand, JsonHasTheDocumentedKeys) {
    const auto r = runSinew("check --json " + modelPath("three_link_pendulum_muscles.nmcb"), Stderr::Discard);
    ASSERT_EQ(r.exitCode, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["ok"].get<bool>());
    EXPECT_EQ(j["bodies"].size(), 4u);
    ASSERT_EQ(j["dofs"].size(), 9u);
    EXPECT_EQ(j["dofs"][0]["name"], "base1tx");
    EXPECT_TRUE(j["dofs"][0]["locked"].get<bool>());
    for (const char* key : {"name", "type", "locked", "position", "velocity"})
        EXPECT_TRUE(j["dofs"][6].contains(key)) << key;
    EXPECT_EQ(j["muscles"].size(), 10u);
    EXPECT_EQ(j["neurons"].size(), 10u);
    EXPECT_EQ(j["splines"].size(), 3u);
    EXPECT_TRUE(j["diagnostics"].is_array());
}

TEST(CheckCommand, ErrorsGiveFileLineAndExitOne) {
    const fs::path bad = tempDir() / "bad.nmcb";
    {
        std::ofstream out(bad);
        out << "<NeuromechanicFile>\n<Bodies>\n<RigidBody Name=\"a\">\n<Mass>-2</Mass>\n"
               "</RigidBody>\n</Bodies>\n</NeuromechanicFile>\n";
    }
    auto r = runSinew("check " + bad.string());
    EXPECT_EQ(r.exitCode, 1);
    EXPECT_NE(r.out.find(bad.string() + ":4: error: NeuromechanicFile/Bodies/RigidBody[a]/Mass: "
                                        "Mass must be > 0 and <= 1e9 kg, got -2"),
              std::string::npos)
        << r.out;
    r = runSinew("check --json " + bad.string(), Stderr::Discard);
    EXPECT_EQ(r.exitCode, 1);
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_FALSE(j["ok"].get<bool>());
    ASSERT_EQ(j["diagnostics"].size(), 1u);
    EXPECT_EQ(j["diagnostics"][0]["line"], 4);
    EXPECT_EQ(j["diagnostics"][0]["severity"], "error");
}

TEST(CheckCommand, UsageErrorsExitTwo) {
    EXPECT_EQ(runSinew("check").exitCode, 2);
    EXPECT_EQ(runSinew("check --no-such-flag x.nmcb").exitCode, 2);
    EXPECT_EQ(runSinew("").exitCode, 2);
    EXPECT_EQ(runSinew("frobnicate").exitCode, 2);
    const auto help = runSinew("check --help");
    EXPECT_EQ(help.exitCode, 0);
    EXPECT_NE(help.out.find("--json"), std::string::npos);
}

TEST(CheckCommand, HostileFilesNeitherCrashNorHang) {
    const fs::path dir = tempDir();
    { std::ofstream(dir / "empty.nmcb"); }
    {
        std::ofstream out(dir / "junk.nmcb", std::ios::binary);
        std::mt19937 rng(7);
        for (int i = 0; i < 1 << 20; ++i) out.put(static_cast<char>(rng() % 256));
    }
    {
        // 100 MB of nesting.
        std::ofstream out(dir / "deep.nmcb", std::ios::binary);
        std::string block;
        for (int i = 0; i < (1 << 20) / 3; ++i) block += "<a>";
        for (int i = 0; i < 100; ++i) out << block;
    }
    { std::ofstream(dir / "text.nmcb") << "just some words, not XML at all"; }
    { std::ofstream(dir / "unclosed.nmcb") << "<NeuromechanicFile><Bodies>"; }
    for (const char* name : {"empty.nmcb", "junk.nmcb", "deep.nmcb", "text.nmcb", "unclosed.nmcb"}) {
        const auto r = runSinew("check " + (dir / name).string());
        EXPECT_FALSE(r.signaled) << name << ": " << r.out.substr(0, 500);
        EXPECT_EQ(r.exitCode, 1) << name << ": " << r.out.substr(0, 500);
        EXPECT_NE(r.out.find("error:"), std::string::npos) << name;
        const auto j = runSinew("check --json " + (dir / name).string(), Stderr::Discard);
        EXPECT_EQ(j.exitCode, 1) << name;
        EXPECT_TRUE(nlohmann::json::accept(j.out)) << name;
    }
    EXPECT_EQ(runSinew("check " + dir.string()).exitCode, 1);          // a folder
    EXPECT_EQ(runSinew("check /no/such/file.nmcb").exitCode, 1);
}

TEST(SaveCommand, RoundTripsAndAppliesSettings) {
    const fs::path out = tempDir() / "saved.nmcb";
    auto r = runSinew("save " + modelPath("three_link_pendulum_muscles.nmcb") + " -o " + out.string() +
                      " --set link1rz=20deg --set link2rz=-0.1");
    ASSERT_EQ(r.exitCode, 0) << r.out;
    r = runSinew("check --json " + out.string(), Stderr::Discard);
    ASSERT_EQ(r.exitCode, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    for (const auto& d : j["dofs"]) {
        if (d["name"] == "link1rz") {
            EXPECT_NEAR(d["position"].get<double>(), 0.3490658503988659, 1e-15);
        }
        if (d["name"] == "link2rz") {
            EXPECT_DOUBLE_EQ(d["position"].get<double>(), -0.1);
        }
    }
    EXPECT_EQ(runSinew("save " + modelPath("pendulum.nmcb") + " -o " + out.string() + " --set nosuch=1").exitCode, 1);
    EXPECT_EQ(runSinew("save " + modelPath("pendulum.nmcb") + " -o " + out.string() + " --set link1rz=abc").exitCode, 1);
}
