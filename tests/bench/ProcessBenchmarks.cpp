// Whole processes, as a user runs them: `sinew check` and `sinew equilibrate` on the tutorial
// model, and `sinew-gui` on Qt's offscreen platform until its window, with the model drawn at
// full quality, is written as a screenshot (an upper bound of "the window shows the model").
// Start-up is most of these: the dynamic loader, static initialisation, the renderer.
#include "ProcessBenchmarks.h"

#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

extern char** environ;

namespace sinew::bench {
namespace {

const std::string kModel = std::string(SINEW_MODELS) + "/three_link_pendulum_muscles.nmcb";

// Runs the program with its output discarded; false when it cannot start or fails.
bool runProcess(const std::vector<std::string>& argv, const std::vector<std::string>& extraEnv) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    std::vector<std::string> envStrings;
    for (char** e = environ; *e; ++e) envStrings.emplace_back(*e);
    for (const auto& e : extraEnv) envStrings.push_back(e);
    std::vector<char*> env;
    for (auto& e : envStrings) env.push_back(e.data());
    env.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), env.data());
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) return false;
    int status = 0;
    if (waitpid(pid, &status, 0) != pid) return false;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

void process(benchmark::State& s, const std::vector<std::string>& argv,
             const std::vector<std::string>& env = {}) {
    for (auto _ : s)
        if (!runProcess(argv, env)) {
            s.SkipWithError(("failed: " + argv[0]).c_str());
            return;
        }
}

}  // namespace

void registerProcessBenchmarks() {
    using benchmark::kMillisecond;
    const std::string cli = SINEW_CLI;
    benchmark::RegisterBenchmark("process_check/ten_muscle", [cli](benchmark::State& s) {
        process(s, {cli, "check", kModel});
    })->Unit(kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark("process_equilibrate/ten_muscle", [cli](benchmark::State& s) {
        process(s, {cli, "equilibrate", kModel, "--set", "link1rz=20deg", "--set",
                    "link2rz=20deg", "--set", "link3rz=20deg"});
    })->Unit(kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark("process_gui_screenshot/ten_muscle", [](benchmark::State& s) {
        const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                          ("sinew-bench-gui-" + std::to_string(getpid()));
        std::filesystem::create_directories(dir);
        process(s,
                {SINEW_GUI, kModel, "--window-size", "1400x900", "--screenshot",
                 (dir / "window.png").string()},
                {"QT_QPA_PLATFORM=offscreen", "SINEW_PREFERENCES=" + (dir / "prefs.json").string(),
                 "XDG_CONFIG_HOME=" + dir.string()});
        std::error_code ignored;
        std::filesystem::remove_all(dir, ignored);
    })->Unit(kMillisecond)->UseRealTime()->Iterations(5);
}

}  // namespace sinew::bench
