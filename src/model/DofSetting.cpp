#include "sinew/model/DofSetting.h"

#include <charconv>
#include <cmath>

namespace sinew::model {

bool parseDofSetting(const std::string& text, DofSetting& out, std::string* error) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
        if (error) *error = "expected DOF=VALUE (e.g. link1rz=20deg), got '" + text + "'";
        return false;
    }
    auto trim = [](std::string t) {
        t.erase(0, t.find_first_not_of(" \t"));
        t.erase(t.find_last_not_of(" \t") + 1);
        return t;
    };
    out.dof = trim(text.substr(0, eq));
    std::string value = trim(text.substr(eq + 1));
    if (out.dof.empty() || value.empty()) {
        if (error) *error = "expected DOF=VALUE (e.g. link1rz=20deg), got '" + text + "'";
        return false;
    }
    double scale = 1;
    for (const char* suffix : {"deg", "°"}) {
        const std::string s(suffix);
        if (value.size() > s.size() && value.compare(value.size() - s.size(), s.size(), s) == 0) {
            value.resize(value.size() - s.size());
            scale = 3.14159265358979323846 / 180;
            break;
        }
    }
    if (value.size() > 3 && value.compare(value.size() - 3, 3, "rad") == 0) value.resize(value.size() - 3);
    const char* first = value.c_str();
    if (*first == '+') ++first;
    double v = 0;
    auto [ptr, ec] = std::from_chars(first, value.c_str() + value.size(), v);
    if (ec != std::errc() || ptr != value.c_str() + value.size() || !std::isfinite(v)) {
        if (error)
            *error = "'" + text.substr(eq + 1) +
                     "' is not a finite number (radians, or degrees with a deg suffix)";
        return false;
    }
    out.value = v * scale;
    return true;
}

}  // namespace sinew::model
