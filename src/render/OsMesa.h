#pragma once
// OSMesa and the OpenGL functions the renderer calls, loaded from libOSMesa the first time a
// renderer draws, not when the program starts. OSMesa's llvmpipe brings in LLVM, and linking
// it made every command pay for loading it: about 60 ms of CPU at start-up, three quarters of
// `sinew check` (issue 17), although only render, atlas and the GUI's view ever draw.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <string>

namespace sinew::render {

#define SINEW_OSMESA_FUNCTIONS(X) \
    X(CreateContextExt) X(DestroyContext) X(GetIntegerv) X(MakeCurrent)
#define SINEW_GL_FUNCTIONS(X)                                                                   \
    X(AttachShader) X(BlendFunc) X(Clear) X(ClearColor) X(ClearDepth) X(ColorMaterial)          \
    X(ColorPointer) X(CompileShader) X(CreateProgram) X(CreateShader) X(CullFace)               \
    X(DeleteProgram) X(DeleteShader) X(DepthFunc) X(DepthMask) X(Disable) X(DisableClientState) \
    X(DrawElements) X(Enable) X(EnableClientState) X(Finish) X(FrontFace) X(Frustum)            \
    X(GetIntegerv) X(GetProgramiv) X(GetShaderInfoLog) X(GetShaderiv) X(GetUniformLocation)     \
    X(LightModeli) X(Lightfv) X(LinkProgram) X(LoadIdentity) X(LoadMatrixd) X(MatrixMode)       \
    X(NormalPointer) X(PopMatrix) X(PushMatrix) X(Scissor) X(ShaderSource) X(Uniform1i)         \
    X(UseProgram) X(VertexPointer) X(Viewport)

// osmesa.CreateContextExt is OSMesaCreateContextExt, gl.Clear is glClear, and so on.
struct OsMesaFunctions {
#define SINEW_DECLARE(name) decltype(&::OSMesa##name) name = nullptr;
    SINEW_OSMESA_FUNCTIONS(SINEW_DECLARE)
#undef SINEW_DECLARE
};
struct GlFunctions {
#define SINEW_DECLARE(name) decltype(&::gl##name) name = nullptr;
    SINEW_GL_FUNCTIONS(SINEW_DECLARE)
#undef SINEW_DECLARE
};

// Loads the library once per process (thread-safe; it stays loaded). False, with a message
// naming the library and the Debian package, when it or one of its functions is missing.
bool loadOsMesa(std::string* error);
// The functions; only after loadOsMesa succeeded.
const OsMesaFunctions& osmesa();
const GlFunctions& gl();

}  // namespace sinew::render
