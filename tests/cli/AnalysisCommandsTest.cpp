// `sinew equilibrate` and `sinew stability` run the way a user runs them.
#include <gtest/gtest.h>

#include "CliRunner.h"
#include <sys/wait.h>

#include <array>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "AnalysisModels.h"
#include "sinew/render/Png.h"

namespace fs = std::filesystem;
using sinew::testing::shippedMuscleModel;

namespace {

const std::string kAt20 = " --set link1rz=20deg --set link2rz=20deg --set link3rz=20deg";

class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        if (!fs::exists(SINEW_CLI)) FAIL() << "sinew is not built: " << SINEW_CLI;
        if (!fs::exists(shippedMuscleModel())) FAIL() << "no shipped model";
        dir_ = fs::temp_directory_path() / ("sinew-analysis-cli-" + std::to_string(::getpid()));
        fs::create_directories(dir_);
    }
    void TearDown() override {
        std::error_code ec;
        if (!dir_.empty()) fs::remove_all(dir_, ec);
    }
    fs::path dir_;
};

}  // namespace

TEST_F(Cli, EquilibrateJsonParsesAndHasTheKeys) {
    const CliResult r = runSinew("equilibrate " + shippedMuscleModel() + kAt20 + " --json", Stderr::Discard);
    ASSERT_EQ(r.exitCode, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    for (const char* k : {"status", "type", "states_before", "states_after", "muscles", "f",
                          "aeq", "beq", "residual", "stability"})
        EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["status"], "solved");
    EXPECT_EQ(j["muscles"].size(), 10u);
    EXPECT_NEAR(j["f"].get<double>(), 128.9606, 5e-4);
    EXPECT_EQ(j["stability"]["counts"]["SOM"], 1);
    for (const auto& v : j["residual"]) EXPECT_LT(std::abs(v.get<double>()), 1e-9);
}

TEST_F(Cli, EquilibrateTextHasTheBlocksInOrder) {
    const CliResult r = runSinew("equilibrate " + shippedMuscleModel() + kAt20, Stderr::Discard);
    ASSERT_EQ(r.exitCode, 0) << r.out;
    size_t at = 0;
    for (const char* m : {"Index State", "Minimize:", "Muscle ---", "f =     128.960",
                          "------------ AEQ' ------------", "------------  BEQ ------------",
                          "      7.52927    -39.05015     11.36277", "AEQ*X-BEQ",
                          "Attempting to set muscles and neurons to equilibrium...",
                          "Index State", "STABILITY ANALYSIS", "TYPE    EIGENVALUE"}) {
        const size_t p = r.out.find(m, at);
        ASSERT_NE(p, std::string::npos) << "'" << m << "' missing or out of order\n" << r.out;
        at = p + 1;
    }
    EXPECT_NE(r.out.find("3                             MuscleLink2A     0.000     0.787    74.800    14.606"),
              std::string::npos);
}

TEST_F(Cli, CcostTypeAndSaveRoundTrip) {
    const std::string out = (dir_ / "eq.nmcb").string();
    const CliResult r = runSinew("equilibrate " + shippedMuscleModel() + kAt20 +
                        " --ccost NeuronLink12A=1 --ccost neuronlink12b=1 --ccost NeuronLink23A=1"
                        " --ccost NeuronLink23B=1 --type minimumactivation -o " + out, Stderr::Discard);
    ASSERT_EQ(r.exitCode, 0) << r.out;
    EXPECT_NE(r.out.find("7                            MuscleLink12A    77.739     0.777    73.852     0.777"),
              std::string::npos) << r.out;
    EXPECT_NE(r.out.find("MuscleLink1B     3.944     4.689    74.668    33.415"), std::string::npos);
    ASSERT_TRUE(fs::exists(out));
    // The saved model is at equilibrium as it stands: stability finds no warning there.
    const CliResult s = runSinew("stability " + out + " --json", Stderr::Discard);
    ASSERT_EQ(s.exitCode, 0) << s.out;
    const auto j = nlohmann::json::parse(s.out);
    EXPECT_TRUE(j["at_equilibrium"].get<bool>()) << j["max_acceleration"];
    EXPECT_LT(j["max_acceleration"].get<double>(), 1e-9);
    EXPECT_EQ(j["modes"].size(), 6u);
    // And it kept the EqCCost values: equilibrating it again changes nothing.
    const CliResult again = runSinew("equilibrate " + out + " --json", Stderr::Discard);
    const auto k = nlohmann::json::parse(again.out);
    EXPECT_NEAR(k["muscles"][1]["x"].get<double>(), 33.415, 5e-4);
    EXPECT_NEAR(k["muscles"][6]["c"].get<double>(), 77.739, 5e-4);
}

TEST_F(Cli, UnknownNeuronNamesTheClosest) {
    const CliResult r = runSinew("equilibrate " + shippedMuscleModel() + " --ccost NeuronLnk2B=1", Stderr::Merge);
    EXPECT_EQ(r.exitCode, 2);
    EXPECT_NE(r.out.find("closest: 'NeuronLink2B'"), std::string::npos) << r.out;
    const CliResult m = runSinew("equilibrate " + shippedMuscleModel() + " --ccost MuscleLink2B=1", Stderr::Merge);
    EXPECT_EQ(m.exitCode, 2);
    EXPECT_NE(m.out.find("'NeuronLink2B'"), std::string::npos) << m.out;
    const CliResult t = runSinew("equilibrate " + shippedMuscleModel() + " --type Fastest", Stderr::Merge);
    EXPECT_EQ(t.exitCode, 2);
}

TEST_F(Cli, InfeasibleExitsOneAndSavesNothing) {
    std::ifstream in(shippedMuscleModel());
    std::stringstream text;
    text << in.rdbuf();
    const std::string weak =
        std::regex_replace(text.str(), std::regex("<MaxForce>80</MaxForce>"), "<MaxForce>0.01</MaxForce>");
    ASSERT_NE(weak, text.str());
    const fs::path file = dir_ / "weak.nmcb", out = dir_ / "never.nmcb";
    std::ofstream(file) << weak;
    const CliResult r = runSinew("equilibrate " + file.string() + kAt20 + " --json -o " + out.string(), Stderr::Discard);
    EXPECT_EQ(r.exitCode, 1);
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["status"], "infeasible");
    EXPECT_FALSE(j["unbalanced_dofs"].empty());
    EXPECT_TRUE(j["stability"].is_null());
    EXPECT_FALSE(fs::exists(out));
    const CliResult t = runSinew("equilibrate " + file.string() + kAt20, Stderr::Discard);
    EXPECT_EQ(t.exitCode, 1);
    EXPECT_NE(t.out.find("Infeasible"), std::string::npos) << t.out;
    EXPECT_EQ(t.out.find("Attempting to set"), std::string::npos);
}

TEST_F(Cli, StabilityWarnsAwayFromEquilibrium) {
    const CliResult r = runSinew("stability " + shippedMuscleModel() + kAt20, Stderr::Discard);
    EXPECT_EQ(r.exitCode, 0);
    EXPECT_NE(r.out.find("STABILITY ANALYSIS"), std::string::npos);
    EXPECT_NE(r.out.find("not a stability verdict"), std::string::npos) << r.out;
}

TEST_F(Cli, AtlasWritesTheTableThePictureAndStopsOnCtrlC) {
    const std::string csv = (dir_ / "atlas.csv").string(), png = (dir_ / "atlas.png").string();
    const CliResult r = runSinew("atlas " + shippedMuscleModel() +
                                     " --sweep link1rz=0deg:20deg:2 --sweep link2rz=-60deg:20deg:3"
                                     " --set link3rz=20deg --threads 2 -o " +
                                     csv + " --png " + png,
                                 Stderr::Discard);
    ASSERT_EQ(r.exitCode, 0) << r.out;
    EXPECT_NE(r.out.find("6 of 6 postures"), std::string::npos) << r.out;
    std::ifstream f(csv);
    std::string header, line;
    std::getline(f, header);
    EXPECT_EQ(header.rfind("link1rz_deg,link2rz_deg,status,f,max_real_part,unstable_modes,", 0), 0u)
        << header;
    int rows = 0;
    bool tutorial = false;
    while (std::getline(f, line)) {
        ++rows;
        if (line.rfind("20,20,solved,128.96", 0) == 0) tutorial = true;  // the seed's f
    }
    EXPECT_EQ(rows, 6);
    EXPECT_TRUE(tutorial);
    sinew::render::Image image;
    ASSERT_TRUE(sinew::render::readPng(png, image));
    EXPECT_EQ(image.width, 900);
    EXPECT_EQ(image.height, 640);

    // Usage errors: exit 2 with the reason.
    for (const char* args : {" --sweep link1rz=0:1", " --sweep link1rz=0:1:2 -o x.txt",
                             " --sweep a=0:1:2 --sweep b=0:1:2 --sweep c=0:1:2 --png p.png"}) {
        const CliResult bad = runSinew("atlas " + shippedMuscleModel() + args);
        EXPECT_EQ(bad.exitCode, 2) << args << "\n" << bad.out;
        EXPECT_NE(bad.out.find("error:"), std::string::npos) << bad.out;
    }
    const CliResult unknown = runSinew("atlas " + shippedMuscleModel() + " --sweep link1ry=0:1:2");
    EXPECT_EQ(unknown.exitCode, 1);
    EXPECT_NE(unknown.out.find("closest: 'link1rz'"), std::string::npos) << unknown.out;

    // Ctrl+C: a grid that takes half a minute here (160 000 postures at 0.33 ms of CPU
    // each on 2 cores), interrupted after 2 s; the table holds what was finished.
    const std::string big = (dir_ / "big.csv").string();
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        const std::string file = shippedMuscleModel();
        std::FILE* null = std::fopen("/dev/null", "w");
        if (null) ::dup2(::fileno(null), 1);
        ::execl(SINEW_CLI, SINEW_CLI, "atlas", file.c_str(), "--sweep", "link1rz=-1:1:400",
                "--sweep", "link2rz=-1:1:400", "--no-progress", "-o", big.c_str(), (char*)nullptr);
        ::_exit(127);
    }
    ::sleep(2);
    ::kill(pid, SIGINT);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << "killed instead of stopping";
    EXPECT_EQ(WEXITSTATUS(status), 130);
    std::ifstream b(big);
    int bigRows = -1;
    while (std::getline(b, line)) ++bigRows;
    EXPECT_GE(bigRows, 0);
    EXPECT_LT(bigRows, 160000);
}

TEST_F(Cli, PatternsWritesTheTableAppliesTheMostStableAndRefusesNonsense) {
    const std::string csv = (dir_ / "patterns.csv").string();
    const std::string saved = (dir_ / "most-stable.nmcb").string();
    const CliResult r =
        runSinew("patterns " + shippedMuscleModel() + kAt20 +
                     " --samples 50 --seed 7 --threads 2 -o " + csv + " --apply -o " + saved,
                 Stderr::Discard);
    ASSERT_EQ(r.exitCode, 0) << r.out;
    EXPECT_NE(r.out.find("50 of 50 sampled"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("a polytope of dimension 7"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("F6's pattern (MinimumActivation): max Re(lambda) = 4.105"),
              std::string::npos)
        << r.out;
    std::ifstream f(csv);
    std::string header, line;
    std::getline(f, header);
    EXPECT_EQ(header.rfind("pattern,kind,max_real_part,unstable_modes,max_acceleration,"
                           "MuscleLink1A_force,",
                           0),
              0u)
        << header;
    int samples = 0;
    while (std::getline(f, line))
        if (line.find(",sample,") != std::string::npos) ++samples;
    EXPECT_EQ(samples, 50);

    // The saved model holds the chosen pattern: F6 is not run on it, but its stability at
    // that state is the study's chosen pattern's.
    const CliResult json = runSinew(
        "patterns " + shippedMuscleModel() + kAt20 + " --samples 50 --seed 7 --threads 1 --json",
        Stderr::Discard);
    ASSERT_EQ(json.exitCode, 0) << json.out;
    const auto j = nlohmann::json::parse(json.out);
    EXPECT_EQ(j["computed"], 50);
    EXPECT_EQ(j["dimension"], 7);
    ASSERT_TRUE(j["refinement"]["attempted"].get<bool>());
    const double chosen = j["refinement"]["improved"].get<bool>()
                              ? j["refinement"]["pattern"]["max_real_part"].get<double>()
                              : j["most_stable"]["max_real_part"].get<double>();
    EXPECT_LE(chosen, j["f6"]["max_real_part"].get<double>());
    const CliResult stability = runSinew("stability " + saved + " --json", Stderr::Discard);
    ASSERT_EQ(stability.exitCode, 0) << stability.out;
    const auto s = nlohmann::json::parse(stability.out);
    double rightmost = -1e300;
    for (const auto& mode : s["modes"]) rightmost = std::max(rightmost, mode["re"].get<double>());
    EXPECT_NEAR(rightmost, chosen, 1e-6 * (1 + std::abs(chosen)));
    EXPECT_LT(s["max_acceleration"].get<double>(), 1e-6);

    // Usage errors: exit 2 with the reason; nothing written.
    for (const char* args : {" --samples 0", " -o x.txt", " -o m.nmcb", " --apply",
                             " -o a.csv -o b.json", " --type Nonsense"}) {
        const CliResult bad = runSinew("patterns " + shippedMuscleModel() + args);
        EXPECT_EQ(bad.exitCode, 2) << args << "\n" << bad.out;
        EXPECT_FALSE(bad.out.empty()) << args;  // the reason (CLI11's words for ranges)
    }
    EXPECT_FALSE(fs::exists("m.nmcb"));
}
