#include "OsMesa.h"

#include <dlfcn.h>

#include <mutex>

namespace sinew::render {
namespace {

constexpr const char* kLibrary = "libOSMesa.so.8";

struct Loaded {
    OsMesaFunctions osmesa;
    GlFunctions gl;
    bool ok = false;
    std::string error;
};

Loaded& loaded() {
    static Loaded l;
    return l;
}

void load(Loaded& l) {
    // Never closed: Mesa keeps thread-local state and atexit handlers of its own.
    void* library = dlopen(kLibrary, RTLD_NOW | RTLD_LOCAL);
    if (!library) {
        const char* why = dlerror();
        l.error = std::string("cannot load OSMesa (") + (why ? why : kLibrary) +
                  "); install the Debian package libosmesa6";
        return;
    }
    bool missing = false;
    auto resolve = [&](const char* symbol, auto& function) {
        function = reinterpret_cast<std::remove_reference_t<decltype(function)>>(
            dlsym(library, symbol));
        if (!function && !missing) {
            missing = true;
            l.error = std::string(kLibrary) + " has no " + symbol +
                      "; install the Debian package libosmesa6";
        }
    };
#define SINEW_RESOLVE(name) resolve("OSMesa" #name, l.osmesa.name);
    SINEW_OSMESA_FUNCTIONS(SINEW_RESOLVE)
#undef SINEW_RESOLVE
#define SINEW_RESOLVE(name) resolve("gl" #name, l.gl.name);
    SINEW_GL_FUNCTIONS(SINEW_RESOLVE)
#undef SINEW_RESOLVE
    l.ok = !missing;
}

}  // namespace

bool loadOsMesa(std::string* error) {
    static std::once_flag once;
    Loaded& l = loaded();
    std::call_once(once, [&] { load(l); });
    if (!l.ok && error) *error = l.error;
    return l.ok;
}

const OsMesaFunctions& osmesa() { return loaded().osmesa; }
const GlFunctions& gl() { return loaded().gl; }

}  // namespace sinew::render
