#pragma once
// Simbody's exception text for a user: on one line, without its "thrown at file:line"
// preamble.
#include <sstream>
#include <string>

namespace sinew::dynamics {

inline std::string oneLine(const std::string& text) {
    std::string out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("SimTK Exception thrown at", 0) == 0) continue;
        const auto a = line.find_first_not_of(" \t");
        if (a == std::string::npos) continue;
        if (!out.empty()) out += ' ';
        out += line.substr(a);
    }
    return out.empty() ? text : out;
}

}  // namespace sinew::dynamics
