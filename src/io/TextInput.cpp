#include "sinew/io/TextInput.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

namespace sinew::io {

namespace {

// The length of the UTF-8 sequence starting at s[i], or 0 when it is not one (RFC 3629:
// no overlong forms, no surrogates, nothing above U+10FFFF).
std::size_t sequenceLength(std::string_view s, std::size_t i) {
    const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char c = b(i);
    if (c < 0x80) return 1;
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF) n = 2;
    else if (c == 0xE0) n = 3, lo = 0xA0;
    else if (c == 0xED) n = 3, hi = 0x9F;
    else if (c >= 0xE1 && c <= 0xEF) n = 3;
    else if (c == 0xF0) n = 4, lo = 0x90;
    else if (c == 0xF4) n = 4, hi = 0x8F;
    else if (c >= 0xF1 && c <= 0xF3) n = 4;
    else return 0;
    if (i + n > s.size()) return 0;
    if (b(i + 1) < lo || b(i + 1) > hi) return 0;
    for (std::size_t k = 2; k < n; ++k)
        if (b(i + k) < 0x80 || b(i + k) > 0xBF) return 0;
    return n;
}

std::string hexByte(unsigned char c) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "0x%02X", c);
    return buf;
}

void locate(std::string_view text, std::size_t offset, TextProblem& p) {
    p.offset = offset;
    p.line = 1;
    std::size_t lineStart = 0;
    for (std::size_t i = 0; i < offset && i < text.size(); ++i)
        if (text[i] == '\n') ++p.line, lineStart = i + 1;
    p.column = static_cast<int>(offset - lineStart) + 1;
}

}  // namespace

bool isValidUtf8(std::string_view s) {
    for (std::size_t i = 0; i < s.size();) {
        const std::size_t n = sequenceLength(s, i);
        if (n == 0) return false;
        i += n;
    }
    return true;
}

bool findTextProblem(std::string_view text, TextProblem& problem) {
    const auto starts = [&](std::string_view prefix) {
        return text.substr(0, prefix.size()) == prefix;
    };
    using namespace std::string_view_literals;
    if (starts("\x00\x00\xFE\xFF"sv) || starts("\xFF\xFE\x00\x00"sv)) {
        locate(text, 0, problem);
        problem.message =
            "the file is UTF-32 text; Sinew reads body files as UTF-8: save it as UTF-8";
        return true;
    }
    if (starts("\xFE\xFF"sv) || starts("\xFF\xFE"sv)) {
        locate(text, 0, problem);
        problem.message =
            "the file is UTF-16 text; Sinew reads body files as UTF-8: save it as UTF-8";
        return true;
    }
    for (std::size_t i = 0; i < text.size();) {
        const unsigned char c = static_cast<unsigned char>(text[i]);
        if (c == 0) {
            locate(text, i, problem);
            problem.message = "not a text file: it contains NUL bytes (column " +
                              std::to_string(problem.column) + ")";
            return true;
        }
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
            locate(text, i, problem);
            problem.message = "the control character " + hexByte(c) + " at column " +
                              std::to_string(problem.column) + " is not allowed in XML; remove it";
            return true;
        }
        const std::size_t n = sequenceLength(text, i);
        if (n == 0) {
            locate(text, i, problem);
            problem.message = "the text is not valid UTF-8 (byte " + hexByte(c) + " at column " +
                              std::to_string(problem.column) +
                              "); Sinew reads body files as UTF-8: convert the file, e.g. "
                              "iconv -f latin1 -t utf-8";
            return true;
        }
        i += n;
    }
    return false;
}

bool readTextFile(const std::string& path, std::string& text, std::string* error, int* line,
                  std::size_t maxBytes, int idleSeconds) {
    text.clear();
    if (line) *line = 0;
    auto fail = [&](const std::string& why) {
        if (error) *error = why;
        text.clear();
        return false;
    };
    // Non-blocking, so that opening a FIFO nobody writes to does not wait for ever.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) return fail(std::string("cannot open file: ") + std::strerror(errno));
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0)
        return fail(std::string("cannot read file: ") + std::strerror(errno));
    if (S_ISDIR(st.st_mode)) return fail("is a directory, not a body file");
    const std::string tooLarge = "the file is larger than " +
                                 std::to_string(maxBytes / (1024 * 1024)) +
                                 " MiB; refusing to load it (a body file is text of a few MiB)";
    const bool regular = S_ISREG(st.st_mode);
    if (regular && static_cast<std::uintmax_t>(st.st_size) > maxBytes) return fail(tooLarge);
    if (regular) text.reserve(static_cast<std::size_t>(st.st_size));
    char buffer[65536];
    const auto idleLimit = std::chrono::steady_clock::now() + std::chrono::seconds(idleSeconds);
    for (;;) {
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n == 0 && S_ISFIFO(st.st_mode) && text.empty()) {
            // A FIFO nobody has opened for writing yet reads as the end: wait a while for
            // its writer, as a blocking open would, but not for ever.
            if (std::chrono::steady_clock::now() > idleLimit)
                return fail("nothing arrived from this FIFO for " + std::to_string(idleSeconds) +
                            " s (no program wrote to it); giving up");
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            continue;
        }
        if (n == 0) break;
        if (n < 0) {
            if (errno == EINTR) continue;
            if (errno != EAGAIN && errno != EWOULDBLOCK)
                return fail(std::string("cannot read file: ") + std::strerror(errno));
            // A pipe or device with nothing to read yet: wait for it, but not for ever.
            pollfd p{fd, POLLIN, 0};
            const int ready = ::poll(&p, 1, idleSeconds * 1000);
            if (ready < 0 && errno == EINTR) continue;
            if (ready == 0)
                return fail("nothing arrived from this pipe or device for " +
                            std::to_string(idleSeconds) + " s; giving up");
            if (ready < 0) return fail(std::string("cannot read file: ") + std::strerror(errno));
            continue;
        }
        const std::size_t got = static_cast<std::size_t>(n);
        if (text.size() + got > maxBytes) return fail(tooLarge);
        if (const void* nul = std::memchr(buffer, 0, got)) {
            text.append(buffer, static_cast<const char*>(nul) - buffer + 1);
            TextProblem problem;
            // There is one (the NUL); a UTF-16 mark, if any, explains it better.
            (void)findTextProblem(text, problem);
            if (line) *line = problem.line;
            return fail(problem.message);
        }
        text.append(buffer, got);
    }
    return true;
}

}  // namespace sinew::io
