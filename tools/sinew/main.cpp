// sinew: the command-line face of Sinew. Subcommands register themselves (Command.h).
#include <algorithm>
#include <iostream>

#include "Command.h"
#include "sinew/Version.h"

namespace sinew::cli {
std::vector<Command>& commandRegistry() {
    static std::vector<Command> registry;
    return registry;
}
}  // namespace sinew::cli

int main(int argc, char** argv) {
    using namespace sinew::cli;
    CLI::App app{"Sinew: a neuromechanical simulator for Neuromechanic body files (.nmcb)",
                 "sinew"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("sinew ") + sinew::kVersion);
    auto& registry = commandRegistry();
    std::sort(registry.begin(), registry.end(),
              [](const Command& a, const Command& b) { return a.order < b.order; });
    std::vector<std::pair<CLI::App*, std::function<int()>>> runners;
    for (auto& c : registry) {
        size_t before = app.get_subcommands({}).size();
        auto run = c.setup(app);
        auto subs = app.get_subcommands({});
        if (subs.size() > before) runners.emplace_back(subs.back(), std::move(run));
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    for (auto& [sub, run] : runners)
        if (sub->parsed()) return run();
    return 2;
}
