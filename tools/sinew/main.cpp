// sinew: the command-line face of Sinew. Subcommands register themselves (Command.h).
#include <algorithm>
#include <iostream>
#include <new>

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
    // Nothing a library throws ends the program with an abort: it is an error message.
    try {
        for (auto& [sub, run] : runners)
            if (sub->parsed()) return run();
    } catch (const std::bad_alloc&) {
        std::cerr << "sinew: error: out of memory\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "sinew: internal error: " << e.what()
                  << "\n(this is a bug in Sinew; please report it with the file that caused it)\n";
        return 1;
    } catch (...) {
        std::cerr << "sinew: internal error: an unknown exception\n"
                     "(this is a bug in Sinew; please report it with the file that caused it)\n";
        return 1;
    }
    return 2;
}
