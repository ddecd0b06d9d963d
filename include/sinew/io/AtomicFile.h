#pragma once
// Writes a whole file so that a reader (or a crash) only ever sees the old or the new
// content: a temporary file in the same folder, flushed to disk, then renamed over the
// target. On failure the target is untouched, the temporary file removed, and error says why.
#include <string_view>
#include <string>

namespace sinew::io {

[[nodiscard]] bool writeFileAtomically(const std::string& path, std::string_view bytes,
                                       std::string* error);

}  // namespace sinew::io
