#pragma once
// Reading text that comes from outside: whole files read with a real size limit whatever
// the file is (a regular file, a pipe, a FIFO, a device such as /dev/zero), and the checks
// that tell text from binary data (NUL bytes, UTF-16) and valid UTF-8 from other encodings.
#include <cstddef>
#include <string>
#include <string_view>

namespace sinew::io {

// Body files are text of a few MiB at most.
inline constexpr std::size_t kMaxTextFileBytes = 256u * 1024u * 1024u;

// Where and why `text` is not plain UTF-8 text.
struct TextProblem {
    std::size_t offset = 0;  // byte offset of the first bad byte
    int line = 1;            // 1-based
    int column = 1;          // 1-based, in bytes
    std::string message;     // e.g. "the text is not valid UTF-8 (byte 0xE9 ...)"
};

// Reads all of path into text. Refuses a directory, more than maxBytes (counted as read,
// not taken from the size the file claims), and a NUL byte (checked as the bytes arrive,
// so /dev/zero is refused at once). A pipe or device that sends nothing for
// `idleSeconds` is given up on. On failure returns false and *error says why, with the
// line in *line when it is about a byte of the file (else 0).
[[nodiscard]] bool readTextFile(const std::string& path, std::string& text, std::string* error,
                                int* line = nullptr, std::size_t maxBytes = kMaxTextFileBytes,
                                int idleSeconds = 10);

// The first problem that makes `text` unusable as XML text: a UTF-16 or UTF-32 byte-order
// mark, a NUL byte, a byte sequence that is not UTF-8 (overlong forms, surrogates and
// code points above U+10FFFF included), or a control character XML does not allow (all of
// U+0000 to U+001F but tab, line feed and carriage return). False when there is none.
[[nodiscard]] bool findTextProblem(std::string_view text, TextProblem& problem);

// True when s is valid UTF-8 (any code point, controls included).
bool isValidUtf8(std::string_view s);

}  // namespace sinew::io
