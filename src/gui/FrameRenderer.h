#pragma once
// The off-screen renderer behind the 3-D view: frames are drawn on a thread of their own
// (the newest request wins, so a fast simulation never queues up frames) and delivered as
// QImages; picks and screenshots are drawn synchronously by the same renderer. Everything
// goes through render::OffscreenRenderer, so the view, Export Screenshot and `sinew render`
// give the same pixels.
#include <QImage>
#include <QObject>
#include <memory>
#include <mutex>
#include <optional>

#include "sinew/render/Camera.h"
#include "sinew/render/Image.h"
#include "sinew/render/OffscreenRenderer.h"
#include "sinew/render/Scene.h"

class QThread;

namespace sinew::gui {

struct FrameRequest {
    render::Scene scene;
    render::Camera camera;
    int width = 0, height = 0;
    render::RenderOptions options;
    quint64 id = 0;
};

class FrameRenderer : public QObject {
    Q_OBJECT
public:
    explicit FrameRenderer(QObject* parent = nullptr);
    ~FrameRenderer() override;

    bool valid() const;
    QString error() const;

    // Queues a frame; a request still waiting is replaced. frameReady follows.
    void request(FrameRequest request);
    // Synchronous, on the calling thread (waits while a frame is being drawn).
    render::Image render(const render::Scene& scene, const render::Camera& camera, int width,
                         int height, const render::RenderOptions& options);
    std::string pick(const render::Scene& scene, const render::Camera& camera, int width,
                     int height, int x, int y);
    std::vector<int> objectIds(const render::Scene& scene, const render::Camera& camera,
                               int width, int height);

    // RGBA8 render::Image -> QImage (a deep copy).
    static QImage toQImage(const render::Image& image);

signals:
    void frameReady(const QImage& image, quint64 id);

private:
    void drawPending();  // on the render thread
    // Made when first needed, with rendererMutex_ held.
    render::OffscreenRenderer& renderer() const;

    mutable std::unique_ptr<render::OffscreenRenderer> renderer_;
    mutable std::mutex rendererMutex_;  // one renderer, one thread at a time
    std::mutex pendingMutex_;
    std::optional<FrameRequest> pending_;
    bool posted_ = false;
    QThread* thread_;
    QObject* worker_;  // lives on thread_: queued calls run there
};

}  // namespace sinew::gui
