#include "FrameRenderer.h"

#include <QThread>

namespace sinew::gui {

FrameRenderer::FrameRenderer(QObject* parent) : QObject(parent) {
    thread_ = new QThread(this);
    thread_->setObjectName(QStringLiteral("sinew-render"));
    worker_ = new QObject;
    worker_->moveToThread(thread_);
    connect(thread_, &QThread::finished, worker_, &QObject::deleteLater);
    thread_->start();
    // Loading OSMesa, making its contexts and compiling the first frame's shaders take a good
    // part of the window's start-up: the render thread does it while the window is built.
    QMetaObject::invokeMethod(
        worker_,
        [this] {
            std::lock_guard lock(rendererMutex_);
            if (renderer_) return;  // someone needed it first
            renderer().render(render::Scene{}, render::Camera{}, 16, 16);
        },
        Qt::QueuedConnection);
}

render::OffscreenRenderer& FrameRenderer::renderer() const {
    if (!renderer_) renderer_ = std::make_unique<render::OffscreenRenderer>();
    return *renderer_;
}

FrameRenderer::~FrameRenderer() {
    thread_->quit();
    thread_->wait();
}

bool FrameRenderer::valid() const {
    std::lock_guard lock(rendererMutex_);
    return renderer().valid();
}

QString FrameRenderer::error() const {
    std::lock_guard lock(rendererMutex_);
    return QString::fromStdString(renderer().error());
}

void FrameRenderer::request(FrameRequest request) {
    bool post = false;
    {
        std::lock_guard lock(pendingMutex_);
        pending_ = std::move(request);
        post = !posted_;
        posted_ = true;
    }
    if (post) QMetaObject::invokeMethod(worker_, [this] { drawPending(); }, Qt::QueuedConnection);
}

void FrameRenderer::drawPending() {
    std::optional<FrameRequest> r;
    {
        std::lock_guard lock(pendingMutex_);
        r.swap(pending_);
        posted_ = false;
    }
    if (!r) return;
    render::Image image;
    {
        std::lock_guard lock(rendererMutex_);
        image = renderer().render(r->scene, r->camera, r->width, r->height, r->options);
    }
    const QImage frame = toQImage(image);
    const quint64 id = r->id;
    QMetaObject::invokeMethod(this, [this, frame, id] { emit frameReady(frame, id); },
                              Qt::QueuedConnection);
}

render::Image FrameRenderer::render(const render::Scene& scene, const render::Camera& camera,
                                    int width, int height, const render::RenderOptions& options) {
    std::lock_guard lock(rendererMutex_);
    return renderer().render(scene, camera, width, height, options);
}

std::string FrameRenderer::pick(const render::Scene& scene, const render::Camera& camera,
                                int width, int height, int x, int y) {
    std::lock_guard lock(rendererMutex_);
    return renderer().pick(scene, camera, width, height, x, y);
}

std::vector<int> FrameRenderer::objectIds(const render::Scene& scene,
                                          const render::Camera& camera, int width, int height) {
    std::lock_guard lock(rendererMutex_);
    return renderer().objectIds(scene, camera, width, height);
}

QImage FrameRenderer::toQImage(const render::Image& image) {
    if (image.empty()) return {};
    QImage q(image.pixels.data(), image.width, image.height, image.width * 4,
             QImage::Format_RGBA8888);
    return q.copy();
}

}  // namespace sinew::gui
