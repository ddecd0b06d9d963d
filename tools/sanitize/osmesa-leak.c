// OSMesa's own leak, for tools/sanitize/lsan.supp: built with
//   clang-14 -fsanitize=address -g tools/sanitize/osmesa-leak.c -o /tmp/osmesa-leak -lOSMesa
// it reports 480 bytes leaked in 5 allocations from OSMesaMakeCurrent, with no Sinew code.
#include <GL/osmesa.h>
#include <stdlib.h>
int main(void) {
    OSMesaContext c = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
    void* buf = malloc(64 * 64 * 4);
    if (!c || !OSMesaMakeCurrent(c, buf, GL_UNSIGNED_BYTE, 64, 64)) return 1;
    OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    OSMesaDestroyContext(c);
    free(buf);
    return 0;
}
