#pragma once
// Internal invariants, checked in every build (not only with NDEBUG unset). A broken one is
// a bug in Sinew, never the user's input (input is validated where it is read and gets an
// error in the user's words): it throws sinew::InternalError naming the file, line and
// condition. Nothing aborts: the programs' top levels report it as an internal error ("this
// is a bug in Sinew; please report it"), the CLI with exit status 1, the GUI in a dialog
// with the window and its unsaved Document kept.
#include <stdexcept>
#include <string>

namespace sinew {

class InternalError : public std::logic_error {
public:
    using std::logic_error::logic_error;
};

[[noreturn]] inline void failedAssertion(const char* file, int line, const char* condition,
                                         const char* what) {
    throw InternalError(std::string(file) + ":" + std::to_string(line) + ": " + what +
                        " (" + condition + " does not hold)");
}

}  // namespace sinew

// SINEW_ASSERT(x.size() == n, "one value per DOF"): what says what the invariant means.
#define SINEW_ASSERT(condition, what)                                          \
    do {                                                                       \
        if (!(condition)) ::sinew::failedAssertion(__FILE__, __LINE__, #condition, what); \
    } while (false)
