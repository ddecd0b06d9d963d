#pragma once
// "link1rz=20deg": a DOF position as users type it on the command line (--set) and in the
// GUI. Radians by default, degrees with a `deg` (or `°`) suffix, an optional `rad` suffix.
#include <string>

namespace sinew::model {

struct DofSetting {
    std::string dof;
    double value = 0;  // radians (or model units for translations)
};

// False with a message when the text is not NAME=FINITE_NUMBER[deg|rad].
[[nodiscard]] bool parseDofSetting(const std::string& text, DofSetting& out, std::string* error);

}  // namespace sinew::model
