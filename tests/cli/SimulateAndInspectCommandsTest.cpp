// `sinew simulate` and `sinew inspect`, run the way a user runs them.
#include <gtest/gtest.h>

#include "CliRunner.h"
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sinew/dynamics/Recording.h"
#include "sinew/io/Document.h"
#include "sinew/model/Compiler.h"

using namespace sinew;
using nlohmann::json;

namespace {

std::string tempDir() {
    // Removed when the test program ends.
    struct Dir {
        std::string path;
        Dir() {
            const auto d = std::filesystem::temp_directory_path() /
                           ("sinew-dyn-cli-" + std::to_string(::getpid()));
            std::filesystem::create_directories(d);
            path = d.string();
        }
        ~Dir() {
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
        }
    };
    static const Dir dir;
    return dir.path;
}

CliResult sinewCli(const std::string& args) { return runSinew(args, Stderr::Separate); }

std::string shipped(const std::string& name) { return std::string(SINEW_MODELS) + "/" + name; }
std::string data(const std::string& name) {
    return std::string(SINEW_TEST_DATA) + "/dynamics/" + name;
}

const char* kTwenty = "--set link1rz=20deg --set link2rz=20deg --set link3rz=20deg";

}  // namespace

TEST(SimulateCli, SummaryWithoutOutput) {
    const CliResult r = sinewCli("simulate " + shipped("three_link_pendulum_muscles.nmcb") + " " + kTwenty);
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("completed"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("101 samples"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("link3rz"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("base1tx"), std::string::npos) << "locked DOFs are not summarised";
    EXPECT_NE(r.out.find("real-time factor"), std::string::npos) << r.out;
}

TEST(SimulateCli, IntegratorNamesIgnoreCase) {
    const CliResult r = sinewCli("simulate " + shipped("three_link_pendulum_muscles.nmcb") +
                                 " --duration 0.05 --integrator cpodes");
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("integrator steps, CPodes, accuracy"), std::string::npos) << r.out;
    const CliResult bad = sinewCli("simulate " + shipped("three_link_pendulum_muscles.nmcb") +
                                   " --integrator Euler");
    EXPECT_EQ(bad.exitCode, 2) << bad.out << bad.err;
    // A retired integrator: the reason, and what to choose instead.
    const CliResult retired = sinewCli("simulate " + shipped("three_link_pendulum_muscles.nmcb") +
                                       " --integrator semiexpliciteuler2");
    EXPECT_EQ(retired.exitCode, 2) << retired.out << retired.err;
    EXPECT_NE(
        retired.err.find("'SemiExplicitEuler2' is no longer offered: Simbody's semi-explicit"),
        std::string::npos)
        << retired.err;
    EXPECT_NE(retired.err.find("; choose one of Automatic, DormandPrince54, Radau5"),
              std::string::npos)
        << retired.err;
}

TEST(SimulateCli, ProgressOnStderrWhenAsked) {
    const std::string run = "simulate " + shipped("three_link_pendulum_muscles.nmcb") + " " + kTwenty +
                            " --duration 0.5";
    const CliResult shown = sinewCli(run + " --progress");
    ASSERT_EQ(shown.exitCode, 0) << shown.err;
    EXPECT_NE(shown.err.find("simulating: t = "), std::string::npos) << shown.err;
    EXPECT_NE(shown.err.find("simulating: completed"), std::string::npos) << shown.err;
    EXPECT_EQ(shown.out.find("simulating"), std::string::npos);  // stdout stays the summary
    const CliResult quiet = sinewCli(run);  // stderr is a pipe here: no progress by default
    EXPECT_EQ(quiet.err.find("simulating"), std::string::npos) << quiet.err;
    EXPECT_EQ(sinewCli(run + " --progress --no-progress").exitCode, 2);
}

TEST(SimulateCli, JsonSummary) {
    const CliResult r = sinewCli("simulate " + shipped("three_link_pendulum_muscles.nmcb") + " " +
                           kTwenty + " --duration 0.5 --interval 0.05 --accuracy 1e-7 --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const json j = json::parse(r.out);
    EXPECT_EQ(j["status"], "completed");
    EXPECT_EQ(j["samples"], 11);
    EXPECT_DOUBLE_EQ(j["duration"].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(j["interval"].get<double>(), 0.05);
    EXPECT_DOUBLE_EQ(j["accuracy"].get<double>(), 1e-7);
    // The file names none: the rule's choice for a model with muscles.
    EXPECT_EQ(j["integrator"], "Radau5");
    EXPECT_EQ(j["integrator_requested"], "Automatic");
    EXPECT_NEAR(j["final_time"].get<double>(), 0.5, 1e-12);
    EXPECT_GT(j["steps"].get<long>(), 10);
    EXPECT_GT(j["real_time_factor"].get<double>(), 0);
    ASSERT_EQ(j["final"].size(), 3u);
    EXPECT_EQ(j["final"][0]["name"], "link1rz");
    EXPECT_TRUE(j["output"].is_null());
}

TEST(SimulateCli, CsvOutputParsesWithEveryColumn) {
    const std::string out = tempDir() + "/run.csv";
    const CliResult r = sinewCli("simulate " + shipped("three_link_pendulum_muscles.nmcb") + " " + kTwenty +
                           " --duration 0.2 -o " + out);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    dynamics::Recording rec;
    std::string error;
    ASSERT_TRUE(dynamics::readCsv(out, rec, &error)) << error;
    ASSERT_EQ(rec.rows.size(), 21u);
    ASSERT_EQ(rec.columns.size(), 1u + 9 + 9 + 10 + 10 + 10);
    EXPECT_EQ(rec.columns[0], "time");
    const int q1 = rec.column("link1rz"), u1 = rec.column("link1rz_velocity");
    const int f = rec.column("MuscleLink1A_force"), a = rec.column("MuscleLink1A_activation");
    ASSERT_GE(q1, 0);
    ASSERT_GE(u1, 0);
    ASSERT_GE(f, 0);
    ASSERT_GE(a, 0);
    EXPECT_NEAR(rec.rows[0][q1], 20 * M_PI / 180, 1e-15);
    EXPECT_EQ(rec.rows[0][u1], 0.0);
    EXPECT_NEAR(rec.rows[0][f], 8.661, 1e-3);  // the force law at 20 deg (sinew inspect)
    EXPECT_DOUBLE_EQ(rec.rows[0][a], 0.11);
    EXPECT_NEAR(rec.rows.back()[0], 0.2, 1e-12);
    EXPECT_NE(rec.rows.back()[q1], rec.rows[0][q1]);
}

TEST(SimulateCli, NmcoOutputKeepsTheModelAndChecks) {
    const std::string csv = tempDir() + "/same.csv", nmco = tempDir() + "/run.nmco";
    const std::string args = "simulate " + shipped("three_link_pendulum_muscles.nmcb") + " " +
                             kTwenty + " --duration 0.1 -o ";
    ASSERT_EQ(sinewCli(args + csv).exitCode, 0);
    const CliResult r = sinewCli(args + nmco);
    ASSERT_EQ(r.exitCode, 0) << r.err;
    // `sinew check` still accepts it (Dynamic is a reserved section).
    const CliResult check = sinewCli("check " + nmco);
    EXPECT_EQ(check.exitCode, 0) << check.out << check.err;
    // The samples are the same numbers as the CSV of the same run.
    io::Document doc;
    io::LoadError le;
    ASSERT_TRUE(doc.loadFile(nmco, &le)) << le.message;
    dynamics::Recording fromNmco, fromCsv;
    std::string error;
    ASSERT_TRUE(dynamics::readDynamic(doc, fromNmco, &error)) << error;
    ASSERT_TRUE(dynamics::readCsv(csv, fromCsv, &error)) << error;
    EXPECT_EQ(fromNmco.columns, fromCsv.columns);
    EXPECT_EQ(fromNmco.rows, fromCsv.rows);
    // The model part is the file with --set applied: it compiles to the 20 deg posture.
    auto loaded = model::loadModel(nmco);
    ASSERT_TRUE(loaded.compiled.ok()) << loaded.compiled.diagnostics.format();
    EXPECT_NEAR(loaded.compiled.model->dof(*loaded.compiled.model->findDof("link2rz")).position,
                20 * M_PI / 180, 1e-12);
    EXPECT_EQ(loaded.compiled.model->muscles.size(), 10u);
    // Simulating the .nmco again replaces its Dynamic element.
    const std::string again = tempDir() + "/again.nmco";
    ASSERT_EQ(sinewCli("simulate " + nmco + " --duration 0.05 -o " + again).exitCode, 0);
    io::Document doc2;
    ASSERT_TRUE(doc2.loadFile(again, &le)) << le.message;
    EXPECT_EQ(io::children(doc2.root(), "Dynamic").size(), 1u);
    dynamics::Recording rec2;
    ASSERT_TRUE(dynamics::readDynamic(doc2, rec2, &error)) << error;
    EXPECT_EQ(rec2.rows.size(), 6u);
}

// A force that used to blow the integration up (MaxForce 1e30 N) is refused before the run,
// by the same range check as `sinew check`; the blow-up handling itself (a NaN or a runaway
// ends the run as Failed and keeps the good samples) is tested on the Simulator.
TEST(SimulateCli, AbsurdForceIsRefusedBeforeTheRun) {
    const std::string out = tempDir() + "/runaway.csv";
    const CliResult r = sinewCli("simulate " + data("runaway_pendulum.nmcb") + " -o " + out);
    EXPECT_EQ(r.exitCode, 1) << r.out << r.err;
    EXPECT_NE(r.err.find("runaway_pendulum.nmcb:154: error: NeuromechanicFile/Muscles/Muscle[Pump]/"
                         "MaxForce: MaxForce must be >= 0 and <= 1e8 N, got 1e+30"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
    const CliResult c = sinewCli("check " + data("runaway_pendulum.nmcb"));
    EXPECT_EQ(c.exitCode, 1);
    EXPECT_NE((c.out + c.err).find("MaxForce must be >= 0 and <= 1e8 N"), std::string::npos)
        << c.out << c.err;
}

TEST(SimulateCli, UsageAndFileErrors) {
    EXPECT_EQ(sinewCli("simulate --help").exitCode, 0);
    EXPECT_NE(sinewCli("simulate --help").out.find("--duration"), std::string::npos);
    EXPECT_EQ(sinewCli("simulate").exitCode, 2);
    EXPECT_EQ(sinewCli("simulate " + shipped("pendulum.nmcb") + " --interval 0").exitCode, 2);
    EXPECT_EQ(sinewCli("simulate " + shipped("pendulum.nmcb") + " --duration -1").exitCode, 2);
    EXPECT_EQ(sinewCli("simulate " + shipped("pendulum.nmcb") + " -o out.txt").exitCode, 2);
    EXPECT_EQ(sinewCli("simulate " + shipped("pendulum.nmcb") + " --integrator Magic").exitCode, 2);
    EXPECT_EQ(sinewCli("simulate " + tempDir() + "/missing.nmcb").exitCode, 1);
    const CliResult bad = sinewCli("simulate " + shipped("pendulum.nmcb") + " --set nosuch=1");
    EXPECT_EQ(bad.exitCode, 1);
    EXPECT_NE(bad.err.find("nosuch"), std::string::npos) << bad.err;
    const CliResult ro = sinewCli("simulate " + shipped("pendulum.nmcb") + " -o /nonexistent-dir/x.csv");
    EXPECT_EQ(ro.exitCode, 1);
}

TEST(SimulateCli, SetInRadiansAndDegreesAgree) {
    const std::string a = tempDir() + "/deg.csv", b = tempDir() + "/rad.csv";
    ASSERT_EQ(sinewCli("simulate " + shipped("pendulum.nmcb") +
                       " --set link1rz=30deg --duration 0.1 -o " + a).exitCode, 0);
    ASSERT_EQ(sinewCli("simulate " + shipped("pendulum.nmcb") +
                       " --set link1rz=0.5235987755982988 --duration 0.1 -o " + b).exitCode, 0);
    dynamics::Recording ra, rb;
    std::string e;
    ASSERT_TRUE(dynamics::readCsv(a, ra, &e));
    ASSERT_TRUE(dynamics::readCsv(b, rb, &e));
    const int q = ra.column("link1rz");
    EXPECT_NEAR(ra.rows[0][q], rb.rows[0][q], 1e-15);
    EXPECT_NEAR(ra.rows.back()[q], rb.rows.back()[q], 1e-12);
}

TEST(InspectCli, JsonAtTheSeedPosture) {
    const CliResult r = sinewCli("inspect " + shipped("three_link_pendulum_muscles.nmcb") + " " + kTwenty +
                           " --json");
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const json j = json::parse(r.out);
    ASSERT_EQ(j["dofs"].size(), 9u);
    EXPECT_EQ(j["dofs"][0]["name"], "base1tx");
    EXPECT_EQ(j["dofs"][0]["locked"], true);
    EXPECT_EQ(j["dofs"][6]["locked"], false);
    EXPECT_NEAR(j["dofs"][6]["position"].get<double>(), 20 * M_PI / 180, 1e-12);
    EXPECT_EQ(j["unlocked_dofs"], json({"link1rz", "link2rz", "link3rz"}));
    ASSERT_EQ(j["mass_matrix"].size(), 3u);
    ASSERT_EQ(j["mass_matrix"][0].size(), 3u);
    EXPECT_DOUBLE_EQ(j["mass_matrix"][0][1].get<double>(), j["mass_matrix"][1][0].get<double>());
    ASSERT_EQ(j["gravity_forces"].size(), 3u);
    // M^-1 G at this posture is minus the seed's BEQ (7.52927 -39.05015 11.36277).
    double M[3][3], G[3];
    for (int i = 0; i < 3; ++i) {
        G[i] = j["gravity_forces"][i];
        for (int k = 0; k < 3; ++k) M[i][k] = j["mass_matrix"][i][k];
    }
    auto det = [](double A[3][3]) {
        return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
               A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
               A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
    };
    const double seed[3] = {-7.52927, 39.05015, -11.36277};
    for (int c = 0; c < 3; ++c) {
        double A[3][3];
        for (int i = 0; i < 3; ++i)
            for (int k = 0; k < 3; ++k) A[i][k] = k == c ? G[i] : M[i][k];
        EXPECT_NEAR(det(A) / det(M), seed[c], 1e-5);
    }
    ASSERT_EQ(j["muscles"].size(), 10u);
    const json& m0 = j["muscles"][0];
    EXPECT_EQ(m0["name"], "MuscleLink1A");
    for (const char* key : {"length", "velocity", "normalized_fiber_length", "afl", "pfl", "fv",
                            "activation", "force"})
        EXPECT_TRUE(m0[key].is_number()) << key;
    EXPECT_DOUBLE_EQ(m0["activation"].get<double>(), 0.11);
    ASSERT_TRUE(m0["moment_arms"].is_object());
    EXPECT_EQ(m0["moment_arms"].size(), 3u);
    EXPECT_GT(m0["moment_arms"]["link1rz"].get<double>(), 0.02);
    EXPECT_EQ(m0["moment_arms"]["link2rz"].get<double>(), 0.0);
}

TEST(InspectCli, TextAndErrors) {
    const CliResult r = sinewCli("inspect " + shipped("three_link_pendulum_muscles.nmcb"));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    for (const char* s : {"Mass matrix", "gravity", "MuscleLink23B", "Moment arms", "link3rz"})
        EXPECT_NE(r.out.find(s), std::string::npos) << s;
    EXPECT_EQ(sinewCli("inspect").exitCode, 2);
    EXPECT_EQ(sinewCli("inspect --help").exitCode, 0);
    EXPECT_EQ(sinewCli("inspect " + tempDir() + "/missing.nmcb").exitCode, 1);
    EXPECT_EQ(sinewCli("inspect " + shipped("pendulum.nmcb") + " --set link1rz=abc").exitCode, 1);
}

TEST(SimulateCli, PerturbedRunsEndWithTheResponse) {
    // The shipped push model: the feedback pendulum recovers from a push and a platform
    // slide; with a push half again as strong it falls.
    const std::string model = shipped("three_link_pendulum_push.nmcb");
    const CliResult r = sinewCli("simulate " + model);
    ASSERT_EQ(r.exitCode, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("response to perturbations"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("link1rz  peak"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("did not recover"), std::string::npos) << r.out;

    const CliResult j = sinewCli("simulate --json " + model);
    ASSERT_EQ(j.exitCode, 0) << j.err;
    const json out = json::parse(j.out);
    const json& response = out.at("response");
    EXPECT_TRUE(response.at("recovered").get<bool>());
    EXPECT_FALSE(response.at("fell").get<bool>());
    ASSERT_EQ(response.at("dofs").size(), 3u);
    const json& link1 = response.at("dofs")[0];
    EXPECT_EQ(link1.at("name"), "link1rz");
    // The platform throws link1 back by more than the push does, when it moves (3 to 3.3 s).
    EXPECT_GT(link1.at("peak_time").get<double>(), 3.0);
    EXPECT_LT(link1.at("peak_time").get<double>(), 3.5);
    EXPECT_GT(link1.at("peak_deviation").get<double>(), 1 * M_PI / 180);
    EXPECT_LE(response.at("recovery_time").get<double>(), 6.0);
    EXPECT_TRUE(link1.at("fall_time").is_null());

    // A stronger push: 0.15 N.
    io::Document doc;
    io::LoadError err;
    ASSERT_TRUE(doc.loadFile(model, &err)) << err.message;
    std::string text = doc.toString();
    const std::string row = "0.5 0.1 0.1</ShapeParameters>";
    ASSERT_NE(text.find(row), std::string::npos);
    text.replace(text.find(row), row.size(), "0.5 0.1 0.15</ShapeParameters>");
    const std::string harder = tempDir() + "/harder.nmcb";
    std::ofstream(harder) << text;
    const CliResult fall = sinewCli("simulate --json " + harder);
    const json fell = json::parse(fall.out);
    EXPECT_TRUE(fell.at("response").at("fell").get<bool>()) << fall.out;
    EXPECT_FALSE(fell.at("response").at("recovered").get<bool>());
    EXPECT_TRUE(fell.at("response").at("recovery_time").is_null());

    // An unperturbed run has no response.
    const CliResult plain =
        sinewCli("simulate --json " + shipped("three_link_pendulum_muscles.nmcb"));
    EXPECT_FALSE(json::parse(plain.out).contains("response"));
}
