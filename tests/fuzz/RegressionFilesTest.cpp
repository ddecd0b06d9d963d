// Every file in tests/fuzz/regressions/ (one per bug found by fuzzing, the sanitizers or by
// hand; each says what it was in a comment) through `sinew check`, `equilibrate` and
// `simulate`, in text and JSON: no signal, exit 0 or 1, and a message when it is 1. Plus the
// inputs that are no file at all (a device, a directory) and a file name that is not UTF-8.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "CliRunner.h"

namespace fs = std::filesystem;

namespace {

std::vector<fs::path> regressionFiles() {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(SINEW_REGRESSIONS))
        if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

std::string lower(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

// A clean exit: no signal, 0 or 1, and for 1 a message saying what went wrong.
void expectCleanExit(const std::string& args, const std::string& what) {
    const CliResult r = runSinew(args);
    EXPECT_FALSE(r.signaled) << what << ": killed by a signal\n" << r.out;
    EXPECT_TRUE(r.exitCode == 0 || r.exitCode == 1) << what << ": exit " << r.exitCode << "\n"
                                                    << r.out;
    if (r.exitCode == 1) {
        const std::string text = lower(r.out);
        EXPECT_TRUE(text.find("error") != std::string::npos ||
                    text.find("infeasible") != std::string::npos ||
                    text.find("failed") != std::string::npos)
            << what << ": exit 1 without a message\n"
            << r.out;
    }
    EXPECT_EQ(r.out.find("internal error"), std::string::npos) << what << "\n" << r.out;
}

// JSON output parses (it used to throw type_error 316 on text that is not UTF-8).
void expectJsonOrNothing(const std::string& args, const std::string& what) {
    const CliResult r = runSinew(args, Stderr::Discard);
    EXPECT_FALSE(r.signaled) << what;
    EXPECT_TRUE(r.exitCode == 0 || r.exitCode == 1) << what << ": exit " << r.exitCode;
    if (r.out.empty()) return;  // refused before any output: the error went to stderr
    EXPECT_FALSE(nlohmann::json::parse(r.out, nullptr, false).is_discarded()) << what << "\n"
                                                                              << r.out;
}

}  // namespace

TEST(RegressionFiles, EveryFileExitsCleanlyFromEveryCommand) {
    const auto files = regressionFiles();
    ASSERT_GE(files.size(), 10u);
    for (const fs::path& f : files) {
        const std::string name = f.filename().string();
        for (const char* command : {"check", "equilibrate", "simulate", "inspect", "stability"}) {
            expectCleanExit(std::string(command) + " " + quoted(f), name + ": " + command);
            expectJsonOrNothing(std::string(command) + " --json " + quoted(f),
                                name + ": " + command + " --json");
        }
    }
}

TEST(RegressionFiles, TheCrashesOfIssue12GiveTheirErrors) {
    const fs::path dir = SINEW_REGRESSIONS;
    struct Expect {
        const char* file;
        const char* command;
        int exitCode;
        const char* words;
    };
    const Expect expected[] = {
        {"infeasible_mehrotra_restoration.nmcb", "equilibrate", 1,
         "Infeasible: the muscles cannot hold"},
        {"singular_mass_matrix.nmcb", "check", 1,
         "'link1rz' (rotation of body 'link1') moves no inertia"},
        {"center_of_mass_1e200.nmcb", "inspect", 1, "CenterOfMass"},
        {"center_of_mass_1e200.nmcb", "equilibrate", 1, "CenterOfMass"},
        {"axis_1e200.nmcb", "check", 1, "Axis"},
        {"axis_1e200.nmcb", "simulate", 1, "Axis"},
        {"latin1_body_name.nmcb", "check --json", 1, "not valid UTF-8"},
        {"output_interval_1e-9.nmcb", "simulate", 1, "OutputInterval"},
        {"simulation_duration_1e300.nmcb", "simulate", 1, "SimulationDuration"},
        {"mismatched_end_tag.nmcb", "check", 1,
         "an end tag does not match the open element <Mass>"},
        {"end_tag_outside_the_root.nmcb", "check", 1,
         ":8: error: malformed XML: the end tag </MuscleSpecificTension> closes no open element"},
    };
    for (const Expect& e : expected) {
        const CliResult r = runSinew(std::string(e.command) + " " + quoted(dir / e.file));
        EXPECT_EQ(r.exitCode, e.exitCode) << e.file << " " << e.command << "\n" << r.out;
        EXPECT_NE(r.out.find(e.words), std::string::npos) << e.file << " " << e.command << "\n"
                                                          << r.out;
    }
}

TEST(RegressionFiles, RunsThatDoNotFitInMemoryAreRefusedFromTheCommandLineToo) {
    // --duration 1e300 said "completed, 0 s simulated" (a float-to-long overflow), and
    // --interval 1e-9 ran for hours.
    for (const char* args : {"--duration 1e300", "--duration 0.1 --interval 1e-9"}) {
        const CliResult r =
            runSinew(std::string("simulate ") + args + " " + SINEW_MODELS "/pendulum.nmcb");
        EXPECT_EQ(r.exitCode, 1) << args << "\n" << r.out;
        EXPECT_NE(r.out.find("samples"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("GiB of memory"), std::string::npos) << r.out;
    }
}

TEST(RegressionFiles, ADeviceOrADirectoryIsRefusedAtOnce) {
    for (const char* path : {"/dev/zero", "/dev/urandom", "/tmp"}) {
        const CliResult r = runSinew(std::string("check ") + path);
        EXPECT_EQ(r.exitCode, 1) << path << "\n" << r.out;
        EXPECT_NE(r.out.find("error"), std::string::npos) << path << "\n" << r.out;
    }
}

TEST(RegressionFiles, AFileNameThatIsNotUtf8GivesValidJson) {
    const fs::path dir =
        fs::temp_directory_path() / ("sinew-regression-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const fs::path file = dir / "caf\xE9.nmcb";  // a Latin-1 file name
    fs::copy_file(std::string(SINEW_MODELS) + "/pendulum.nmcb", file,
                  fs::copy_options::overwrite_existing);
    for (const char* command : {"check --json", "simulate --duration 0.05 --json",
                                "equilibrate --json", "stability --json"}) {
        const CliResult r = runSinew(std::string(command) + " " + quoted(file), Stderr::Discard);
        EXPECT_FALSE(r.signaled) << command;
        EXPECT_FALSE(nlohmann::json::parse(r.out, nullptr, false).is_discarded()) << command << "\n"
                                                                                  << r.out;
    }
    fs::remove_all(dir);
}
