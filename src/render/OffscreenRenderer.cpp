// OSMesa (llvmpipe) renderer: supersampled tiles, box-downsampled into the output Image.
#include "sinew/render/OffscreenRenderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "Legend.h"
#include "Mesh.h"
#include "OsMesa.h"

namespace sinew::render {
namespace {

constexpr int kTileLimit = 2048;  // supersampled pixels per tile side (bounds memory)

const char* kVertexShader = R"(#version 120
varying vec3 vNormal;
varying vec3 vPosition;
varying vec4 vColor;
void main() {
    vec4 p = gl_ModelViewMatrix * gl_Vertex;
    vPosition = p.xyz;
    vNormal = gl_NormalMatrix * gl_Normal;
    vColor = gl_Color;
    gl_Position = gl_ProjectionMatrix * p;
}
)";

// Lighting in linear light (colours are sRGB): a key light from the upper left, a fill from
// the right, a sky/ground ambient and a soft highlight. Unlit fragments are the exact colour.
const char* kFragmentShader = R"(#version 120
uniform int uLit;
varying vec3 vNormal;
varying vec3 vPosition;
varying vec4 vColor;
void main() {
    if (uLit == 0) { gl_FragColor = vColor; return; }
    vec3 n = normalize(vNormal);
    if (!gl_FrontFacing) n = -n;
    vec3 v = normalize(-vPosition);
    if (dot(n, v) < 0.0) n = -n;
    vec3 base = pow(vColor.rgb, vec3(2.2));
    vec3 key = normalize(vec3(-0.35, 0.65, 0.70));
    vec3 fill = normalize(vec3(0.75, 0.05, 0.65));
    float ambient = mix(0.08, 0.22, 0.5 + 0.5 * n.y);
    float diffuse = 0.80 * max(dot(n, key), 0.0) + 0.24 * max(dot(n, fill), 0.0);
    vec3 h = normalize(key + v);
    float specular = 0.22 * pow(max(dot(n, h), 0.0), 60.0);
    vec3 c = base * (ambient + diffuse) + vec3(specular);
    gl_FragColor = vec4(pow(clamp(c, 0.0, 1.0), vec3(1.0 / 2.2)), vColor.a);
}
)";

GLuint compile(GLenum type, const char* source, std::string& log) {
    GLuint s = gl().CreateShader(type);
    gl().ShaderSource(s, 1, &source, nullptr);
    gl().CompileShader(s);
    GLint ok = 0;
    gl().GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char buf[2048];
        gl().GetShaderInfoLog(s, sizeof buf, nullptr, buf);
        log += buf;
        gl().DeleteShader(s);
        return 0;
    }
    return s;
}

// What a tile needs to set up its projection.
struct Projection {
    double nearPlane, farPlane, tanHalfY, aspect;
};

}  // namespace

// One OSMesa context with the buffer it draws into. The renderer keeps two: one for the
// (supersampled, lit) pictures and one for id, mask and pick passes, so that alternating
// between them never makes Mesa reallocate its framebuffers.
struct Surface {
    explicit Surface(bool shaders) : wantShaders(shaders) {}
    Surface(const Surface&) = delete;
    Surface& operator=(const Surface&) = delete;

    OSMesaContext context = nullptr;
    bool wantShaders;
    std::vector<std::uint8_t> buffer;
    int bufferWidth = 0, bufferHeight = 0;
    GLuint program = 0;
    GLint litLocation = -1;
    bool initialised = false;
    int maxViewport = kTileLimit;

    ~Surface() {
        if (context) osmesa().DestroyContext(context);
    }

    bool create(std::string& error) {
        if (!loadOsMesa(&error)) return false;
        context = osmesa().CreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
        if (!context) error = "OSMesaCreateContextExt failed (no OSMesa/llvmpipe?)";
        return context != nullptr;
    }

    // Binds the context to a buffer of at least w x h; drawing uses its lower-left w x h
    // corner (drawRegion's viewport and scissor). Mesa's OSMesa keeps the framebuffer of every
    // size a context was ever bound at (about a frame's worth per change: the GUI's fast and
    // full-quality frames alternated, 20 MB per simulation run), so the buffer never shrinks
    // and grows in powers of two: a handful of sizes over a process's life.
    bool makeCurrent(int w, int h, std::string& error) {
        auto grown = [](int have, int want) {
            int n = std::max(have, 1);
            while (n < want) n *= 2;
            return n;
        };
        const int bw = grown(bufferWidth, w), bh = grown(bufferHeight, h);
        const std::size_t need = static_cast<std::size_t>(bw) * bh * 4;
        if (buffer.size() < need) buffer.resize(need);
        if (!osmesa().MakeCurrent(context, buffer.data(), GL_UNSIGNED_BYTE, bw, bh)) {
            error = "OSMesaMakeCurrent failed for a " + std::to_string(bw) + "x" +
                    std::to_string(bh) + " buffer";
            return false;
        }
        bufferWidth = bw, bufferHeight = bh;
        if (!initialised) initialise();
        return true;
    }

    void initialise() {
        initialised = true;
        GLint dims[2] = {0, 0};
        gl().GetIntegerv(GL_MAX_VIEWPORT_DIMS, dims);
        int mw = 0, mh = 0;
        osmesa().GetIntegerv(OSMESA_MAX_WIDTH, &mw);
        osmesa().GetIntegerv(OSMESA_MAX_HEIGHT, &mh);
        int m = kTileLimit;
        for (int d : {dims[0], dims[1], mw, mh})
            if (d > 0) m = std::min(m, d);
        maxViewport = m;
        if (!wantShaders) return;  // unlit passes use the fixed-function pipeline
        std::string log;
        GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader, log);
        GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader, log);
        if (vs && fs) {
            program = gl().CreateProgram();
            gl().AttachShader(program, vs);
            gl().AttachShader(program, fs);
            gl().LinkProgram(program);
            GLint ok = 0;
            gl().GetProgramiv(program, GL_LINK_STATUS, &ok);
            if (!ok) {
                gl().DeleteProgram(program);
                program = 0;
            } else {
                litLocation = gl().GetUniformLocation(program, "uLit");
            }
        }
        if (vs) gl().DeleteShader(vs);
        if (fs) gl().DeleteShader(fs);
        // Without shaders the fixed-function pipeline below still draws (Gouraud lit).
    }

    void setLighting(bool lit) {
        if (program) {
            gl().UseProgram(program);
            gl().Uniform1i(litLocation, lit ? 1 : 0);
            return;
        }
        if (!lit) {
            gl().Disable(GL_LIGHTING);
            return;
        }
        gl().Enable(GL_LIGHTING);
        gl().Enable(GL_LIGHT0);
        gl().Enable(GL_NORMALIZE);
        gl().Enable(GL_COLOR_MATERIAL);
        gl().ColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
        gl().LightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
        gl().MatrixMode(GL_MODELVIEW);
        gl().PushMatrix();
        gl().LoadIdentity();
        const GLfloat position[4] = {-0.35f, 0.65f, 0.7f, 0.0f};
        const GLfloat diffuse[4] = {0.8f, 0.8f, 0.8f, 1.0f};
        const GLfloat ambient[4] = {0.3f, 0.3f, 0.3f, 1.0f};
        gl().Lightfv(GL_LIGHT0, GL_POSITION, position);
        gl().Lightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
        gl().Lightfv(GL_LIGHT0, GL_AMBIENT, ambient);
        gl().PopMatrix();
    }

    static void draw(const detail::Batch& b) {
        if (b.indices.empty()) return;
        const GLsizei stride = sizeof(detail::Vertex);
        gl().EnableClientState(GL_VERTEX_ARRAY);
        gl().EnableClientState(GL_NORMAL_ARRAY);
        gl().EnableClientState(GL_COLOR_ARRAY);
        gl().VertexPointer(3, GL_FLOAT, stride, b.vertices[0].p);
        gl().NormalPointer(GL_FLOAT, stride, b.vertices[0].n);
        gl().ColorPointer(4, GL_UNSIGNED_BYTE, stride, b.vertices[0].c);
        gl().DrawElements(GL_TRIANGLES, static_cast<GLsizei>(b.indices.size()), GL_UNSIGNED_INT,
                          b.indices.data());
        gl().DisableClientState(GL_COLOR_ARRAY);
        gl().DisableClientState(GL_NORMAL_ARRAY);
        gl().DisableClientState(GL_VERTEX_ARRAY);
    }

    // Draws the sub-rectangle [x0, x0 + w) x [y0, y0 + h) (OpenGL pixels, bottom-up) of a
    // fullW x fullH picture into the lower-left corner of the current buffer.
    void drawRegion(const detail::Mesh& mesh, const detail::Batch& ribbons, const Eigen::Matrix4d& view,
                    const Projection& pr,
                    int fullW, int fullH, int x0, int y0, int w, int h, const Color& clear) {
        const double top = pr.nearPlane * pr.tanHalfY, right = top * pr.aspect;
        const double l = -right + 2 * right * x0 / fullW, r = -right + 2 * right * (x0 + w) / fullW;
        const double b = -top + 2 * top * y0 / fullH, t = -top + 2 * top * (y0 + h) / fullH;
        gl().Viewport(0, 0, w, h);
        gl().Scissor(0, 0, w, h);  // the buffer may be larger (makeCurrent): clear only this corner
        gl().Enable(GL_SCISSOR_TEST);
        gl().Disable(GL_DITHER);
        gl().Disable(GL_BLEND);
        gl().Disable(GL_CULL_FACE);
        gl().Enable(GL_DEPTH_TEST);
        gl().DepthFunc(GL_LESS);
        gl().DepthMask(GL_TRUE);
        gl().ClearColor(static_cast<GLfloat>(clear.r), static_cast<GLfloat>(clear.g),
                        static_cast<GLfloat>(clear.b), 1.0f);
        gl().ClearDepth(1.0);
        gl().Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        gl().MatrixMode(GL_PROJECTION);
        gl().LoadIdentity();
        gl().Frustum(l, r, b, t, pr.nearPlane, pr.farPlane);
        gl().MatrixMode(GL_MODELVIEW);
        gl().LoadMatrixd(view.data());
        setLighting(true);
        draw(mesh.lit);
        setLighting(false);
        draw(mesh.unlit);
        draw(ribbons);
        if (!mesh.translucent.indices.empty()) {
            // Over the opaque picture, hidden by what is in front, not hiding each other;
            // only the near side of each solid, so a ghost is as translucent as it says
            // (Mesh.cpp's solids wind clockwise seen from outside).
            gl().Enable(GL_BLEND);
            gl().BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
            gl().DepthMask(GL_FALSE);
            gl().Enable(GL_CULL_FACE);
            gl().FrontFace(GL_CW);
            gl().CullFace(GL_BACK);
            setLighting(true);
            draw(mesh.translucent);
            setLighting(false);
            gl().FrontFace(GL_CCW);
            gl().Disable(GL_CULL_FACE);
            gl().DepthMask(GL_TRUE);
            gl().Disable(GL_BLEND);
        }
        gl().Finish();
    }

    // Renders with `s` samples per axis in equal tiles and box-downsamples; `sink` receives
    // each output pixel's RGB (x, y from the top-left).
    template <class Sink>
    bool renderTiled(const detail::Mesh& mesh, const detail::Batch& ribbons, const Camera& camera,
                     const Projection& pr, int width,
                     int height, int s, const Color& clear, std::string& error, Sink&& sink) {
        const int fullW = width * s, fullH = height * s;
        // Tiles no larger than the viewport limit, as equal as possible, whole output pixels.
        const int limit = std::max(s, (maxViewport / s) * s);
        const int nx = (fullW + limit - 1) / limit, ny = (fullH + limit - 1) / limit;
        const int tileW = ((width + nx - 1) / nx) * s, tileH = ((height + ny - 1) / ny) * s;
        if (!makeCurrent(std::min(fullW, tileW), std::min(fullH, tileH), error)) return false;
        const int bw = bufferWidth;
        const Eigen::Matrix4d view = camera.viewMatrix();
        const int area = s * s;
        for (int y0 = 0; y0 < fullH; y0 += tileH)
            for (int x0 = 0; x0 < fullW; x0 += tileW) {
                const int w = std::min(tileW, fullW - x0), h = std::min(tileH, fullH - y0);
                drawRegion(mesh, ribbons, view, pr, fullW, fullH, x0, y0, w, h, clear);
                for (int gy = y0 / s; gy < (y0 + h) / s; ++gy)
                    for (int ox = x0 / s; ox < (x0 + w) / s; ++ox) {
                        unsigned sum[3] = {0, 0, 0};
                        for (int j = 0; j < s; ++j) {
                            const std::uint8_t* row =
                                buffer.data() + (static_cast<std::size_t>(gy * s - y0 + j) * bw + (ox * s - x0)) * 4;
                            for (int i = 0; i < s; ++i)
                                sum[0] += row[4 * i], sum[1] += row[4 * i + 1], sum[2] += row[4 * i + 2];
                        }
                        const std::uint8_t rgb[3] = {
                            static_cast<std::uint8_t>((sum[0] + area / 2) / area),
                            static_cast<std::uint8_t>((sum[1] + area / 2) / area),
                            static_cast<std::uint8_t>((sum[2] + area / 2) / area)};
                        sink(ox, height - 1 - gy, rgb);
                    }
            }
        return true;
    }

};

struct OffscreenRenderer::Impl {
    Surface picture{true};  // lit, supersampled
    Surface passes{false};  // ids and highlight masks: unlit, one sample
    Surface picks{false};   // 1x1 pick renders
    std::string error;

    // The camera-independent meshes of the last scene, per colouring (the GUI redraws the
    // same scene from many cameras).
    struct CachedSolids {
        bool valid = false;
        std::uint64_t key = 0;
        detail::Mesh mesh;
    };
    CachedSolids cache[3];

    const detail::Mesh& solids(const Scene& scene, detail::MeshColoring coloring) {
        CachedSolids& c = cache[static_cast<int>(coloring)];
        const std::uint64_t key = detail::solidsKey(scene, coloring);
        if (!c.valid || c.key != key) {
            c.mesh = detail::buildSolids(scene, coloring);
            c.key = key;
            c.valid = true;
        }
        return c.mesh;
    }

    bool check(int width, int height) {
        error.clear();
        if (!picture.context || !passes.context || !picks.context) {
            error = "no OSMesa context";
            return false;
        }
        if (width < 1 || height < 1 || width > kMaxImageSize || height > kMaxImageSize) {
            error = "image size " + std::to_string(width) + "x" + std::to_string(height) +
                    " is outside 1.." + std::to_string(kMaxImageSize);
            return false;
        }
        return true;
    }

    static Projection projectionFor(const Scene& scene, const Camera& camera, int width, int height) {
        const Eigen::Vector3d eye = camera.eye(), forward = -camera.backward();
        const Eigen::Vector3d c = 0.5 * (scene.sceneMin + scene.sceneMax);
        const double radius = 0.5 * (scene.sceneMax - scene.sceneMin).norm() * 1.05 + 1e-3;
        const double dc = (c - eye).dot(forward);
        Projection p;
        p.farPlane = std::max(dc + radius, 1e-3);
        p.nearPlane = std::max(dc - radius, p.farPlane * 1e-4);
        p.tanHalfY = std::tan(std::clamp(camera.fieldOfViewDegrees, 1.0, 170.0) * 3.14159265358979323846 / 360.0);
        p.aspect = static_cast<double>(width) / height;
        return p;
    }

    static detail::ViewInfo viewInfo(const Camera& camera, const Projection& p, int height) {
        detail::ViewInfo v;
        v.eye = camera.eye();
        v.forward = -camera.backward();
        v.worldPerPixelAtDepth1 = 2 * p.tanHalfY / height;
        v.lineScale = std::max(1.0, height / 1080.0);
        v.nearDepth = p.nearPlane;
        return v;
    }

    // Draws an anti-aliased outline of `mask` (1 = highlighted) around it.
    static void outline(Image& image, const std::vector<std::uint8_t>& mask, double radius) {
        const int w = image.width, h = image.height;
        const int reach = static_cast<int>(std::ceil(radius + 1));
        std::vector<float> nearest(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity());
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                if (!mask[static_cast<std::size_t>(y) * w + x]) continue;
                bool edge = false;
                for (int k = 0; k < 4 && !edge; ++k) {
                    const int nx = x + (k == 0) - (k == 1), ny = y + (k == 2) - (k == 3);
                    edge = nx < 0 || ny < 0 || nx >= w || ny >= h || !mask[static_cast<std::size_t>(ny) * w + nx];
                }
                if (!edge) continue;
                for (int dy = -reach; dy <= reach; ++dy)
                    for (int dx = -reach; dx <= reach; ++dx) {
                        const int px = x + dx, py = y + dy;
                        if (px < 0 || py < 0 || px >= w || py >= h) continue;
                        float& d = nearest[static_cast<std::size_t>(py) * w + px];
                        d = std::min(d, std::sqrt(static_cast<float>(dx * dx + dy * dy)));
                    }
            }
        const std::uint8_t colour[3] = {255, 184, 0};
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * w + x;
                if (mask[i] || !std::isfinite(nearest[i])) continue;
                const double a = std::clamp(radius + 0.5 - nearest[i], 0.0, 1.0);
                if (a <= 0) continue;
                std::uint8_t* p = image.at(x, y);
                for (int c = 0; c < 3; ++c)
                    p[c] = static_cast<std::uint8_t>(std::lround(p[c] + (colour[c] - p[c]) * a));
            }
    }
};

OffscreenRenderer::OffscreenRenderer() : impl_(std::make_unique<Impl>()) {
    if (impl_->picture.create(impl_->error) && impl_->passes.create(impl_->error)) impl_->picks.create(impl_->error);
}

OffscreenRenderer::~OffscreenRenderer() = default;

bool OffscreenRenderer::valid() const { return impl_->picture.context && impl_->passes.context && impl_->picks.context; }

const std::string& OffscreenRenderer::error() const { return impl_->error; }

Image OffscreenRenderer::render(const Scene& scene, const Camera& camera, int width, int height) {
    return render(scene, camera, width, height, RenderOptions{});
}

Image OffscreenRenderer::render(const Scene& scene, const Camera& camera, int width, int height,
                                const RenderOptions& options) {
    if (!impl_->check(width, height)) return {};
    int s = options.supersampling;
    if (s <= 0) s = static_cast<long long>(width) * height <= 1920LL * 1088 ? 3 : 2;
    s = std::clamp(s, 1, 4);
    const Projection pr = Impl::projectionFor(scene, camera, width, height);
    const detail::ViewInfo vi = Impl::viewInfo(camera, pr, height);
    const detail::Mesh& mesh = impl_->solids(scene, detail::MeshColoring::Display);
    const detail::Batch ribbons = detail::buildRibbons(scene, vi, detail::MeshColoring::Display);

    Image image(width, height);
    const bool ok = impl_->picture.renderTiled(mesh, ribbons, camera, pr, width, height, s, scene.background, impl_->error,
                                               [&](int x, int y, const std::uint8_t* rgb) {
                                           std::uint8_t* p = image.at(x, y);
                                           p[0] = rgb[0], p[1] = rgb[1], p[2] = rgb[2], p[3] = 255;
                                       });
    if (!ok) return {};

    if (options.drawHighlight &&
        std::any_of(scene.primitives.begin(), scene.primitives.end(), [](const Primitive& p) { return p.highlighted; })) {
        const detail::Mesh& maskMesh = impl_->solids(scene, detail::MeshColoring::Highlight);
        const detail::Batch maskRibbons = detail::buildRibbons(scene, vi, detail::MeshColoring::Highlight);
        std::vector<std::uint8_t> mask(static_cast<std::size_t>(width) * height, 0);
        if (!impl_->passes.renderTiled(maskMesh, maskRibbons, camera, pr, width, height, 1, Color{0, 0, 0}, impl_->error,
                                       [&](int x, int y, const std::uint8_t* rgb) {
                                    mask[static_cast<std::size_t>(y) * width + x] = rgb[0] > 127;
                                }))
            return {};
        Impl::outline(image, mask, 2.0 * vi.lineScale);
    }
    if (options.drawLegend) detail::drawLegend(image, scene.legend, scene.background);
    detail::drawCaption(image, options.caption, scene.background);
    return image;
}

std::vector<int> OffscreenRenderer::objectIds(const Scene& scene, const Camera& camera, int width, int height) {
    if (!impl_->check(width, height)) return {};
    const Projection pr = Impl::projectionFor(scene, camera, width, height);
    const detail::ViewInfo vi = Impl::viewInfo(camera, pr, height);
    const detail::Mesh& mesh = impl_->solids(scene, detail::MeshColoring::ObjectId);
    const detail::Batch ribbons = detail::buildRibbons(scene, vi, detail::MeshColoring::ObjectId);
    std::vector<int> ids(static_cast<std::size_t>(width) * height, -1);
    if (!impl_->passes.renderTiled(mesh, ribbons, camera, pr, width, height, 1, Color{0, 0, 0}, impl_->error,
                                   [&](int x, int y, const std::uint8_t* rgb) {
                                ids[static_cast<std::size_t>(y) * width + x] = detail::decodeId(rgb);
                            }))
        return {};
    return ids;
}

int OffscreenRenderer::pickObject(const Scene& scene, const Camera& camera, int width, int height, int x, int y) {
    if (!impl_->check(width, height)) return -1;
    if (x < 0 || y < 0 || x >= width || y >= height) return -1;
    const Projection pr = Impl::projectionFor(scene, camera, width, height);
    const detail::ViewInfo vi = Impl::viewInfo(camera, pr, height);
    const detail::Mesh& mesh = impl_->solids(scene, detail::MeshColoring::ObjectId);
    const detail::Batch ribbons = detail::buildRibbons(scene, vi, detail::MeshColoring::ObjectId);
    // Only the one pixel: a 1x1 viewport whose frustum is that pixel's slice of the view.
    if (!impl_->picks.makeCurrent(1, 1, impl_->error)) return -1;
    impl_->picks.drawRegion(mesh, ribbons, camera.viewMatrix(), pr, width, height, x, height - 1 - y, 1, 1, Color{0, 0, 0});
    const int id = detail::decodeId(impl_->picks.buffer.data());
    return id >= 0 && id < static_cast<int>(scene.objects.size()) ? id : -1;
}

std::string OffscreenRenderer::pick(const Scene& scene, const Camera& camera, int width, int height, int x, int y) {
    const int id = pickObject(scene, camera, width, height, x, y);
    return id >= 0 ? scene.objects[id].name : std::string();
}

}  // namespace sinew::render
