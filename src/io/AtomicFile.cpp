#include "sinew/io/AtomicFile.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>

namespace sinew::io {

bool writeFileAtomically(const std::string& path, std::string_view bytes, std::string* error) {
    std::random_device rd;
    const std::string tmp =
        path + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(rd() % 100000);
    FILE* f = std::fopen(tmp.c_str(), "wb");
    // Messages name the file the user asked for, not the temporary one beside it.
    if (!f) {
        if (error)
            *error = "cannot write " + path + ": " + std::strerror(errno) +
                     " (a new file must be allowed in its folder)";
        return false;
    }
    bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    ok = (std::fflush(f) == 0) && ok;
    ok = (::fsync(::fileno(f)) == 0) && ok;
    const int writeErrno = errno;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) {
        std::remove(tmp.c_str());
        if (error)
            *error =
                "cannot write " + path + ": " + std::strerror(writeErrno) + "; it is unchanged";
        return false;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const int e = errno;
        std::remove(tmp.c_str());
        if (error)
            *error = "cannot replace " + path + ": " + std::strerror(e) + "; it is unchanged";
        return false;
    }
    return true;
}

}  // namespace sinew::io
