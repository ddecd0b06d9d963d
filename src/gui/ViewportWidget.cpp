#include "ViewportWidget.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QTimer>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "FrameRenderer.h"
#include "session/ModelSession.h"
#include "PreferencesStore.h"
#include "ScenePicking.h"
#include "session/SimulationController.h"

namespace sinew::gui {

namespace {
constexpr double kOrbitDegreesPerPixel = 0.4;
constexpr int kClickSlop = 3;  // pixels a press may move and still be a click
}  // namespace

ViewportWidget::ViewportWidget(ModelSession* session, PreferencesStore* prefs, QWidget* parent)
    : QWidget(parent), session_(session), prefs_(prefs), renderer_(new FrameRenderer(this)) {
    setObjectName(QStringLiteral("Viewport"));
    setMinimumSize(200, 150);
    setFocusPolicy(Qt::StrongFocus);
    setAttribute(Qt::WA_OpaquePaintEvent);
    hold_ = new QTimer(this);
    hold_->setSingleShot(true);
    connect(hold_, &QTimer::timeout, this, &ViewportWidget::releaseFrames);
    refine_ = new QTimer(this);
    refine_->setSingleShot(true);
    refine_->setInterval(250);
    connect(refine_, &QTimer::timeout, this, [this] {
        interacting_ = false;
        requestFrame();
    });
    connect(renderer_, &FrameRenderer::frameReady, this, [this](const QImage& image, quint64 id) {
        if (image.isNull() || id < shownId_) return;
        frame_ = image;
        frame_.setDevicePixelRatio(devicePixelRatioF());
        shownId_ = id;
        ++framesShown_;
        update();
        emit frameShown();
        if (isSettled()) emit settled();
    });
    connect(session_, &ModelSession::modelReplaced, this, &ViewportWidget::onModelReplaced);
    connect(session_, &ModelSession::stateChanged, this, &ViewportWidget::redraw);
    connect(prefs_, &PreferencesStore::changed, this, &ViewportWidget::redraw);
}

ViewportWidget::~ViewportWidget() = default;

QSize ViewportWidget::frameSize() const {
    const qreal dpr = devicePixelRatioF();
    return QSize(std::max(1, static_cast<int>(std::lround(width() * dpr))),
                 std::max(1, static_cast<int>(std::lround(height() * dpr))));
}

double ViewportWidget::aspect() const {
    const QSize s = frameSize();
    return static_cast<double>(s.width()) / s.height();
}

void ViewportWidget::onModelReplaced() {
    pose_.reset();  // a pose of the model that was open
    cameraSet_ = false;
    highlight_.clear();
    viewName_ = QStringLiteral("default");
    if (!session_->hasModel()) {
        scene_ = {};
        frame_ = {};
        update();
        return;
    }
    redraw();
}

void ViewportWidget::redraw() {
    if (!session_->hasModel()) return;
    scene_ = render::buildScene(shownSnapshot(), prefs_->preferences(), highlight_.toStdString());
    if (!cameraSet_) {
        camera_ = render::namedView(scene_, viewName_.toStdString(), aspect());
        cameraSet_ = true;
    }
    addOverlays();
    requestFrame();
}

const dynamics::Snapshot& ViewportWidget::shownSnapshot() const {
    return pose_ ? *pose_ : session_->snapshot();
}

void ViewportWidget::showPose(const dynamics::Snapshot& pose, bool moving) {
    pose_ = pose;
    if (moving) interacting_ = true;  // fast frames while it moves; refine_ ends them
    redraw();
}

void ViewportWidget::clearPose() {
    if (!pose_) return;
    pose_.reset();
    redraw();
}

std::vector<Eigen::Vector3d> ViewportWidget::handles() const {
    if (highlight_.isEmpty() || placing_) return {};
    for (const auto& m : shownSnapshot().muscles)
        if (QString::fromStdString(m.name).compare(highlight_, Qt::CaseInsensitive) == 0)
            return m.path;
    return {};
}

void ViewportWidget::addOverlays() {
    // Unpickable (object -1), unlit dots over the model: the points being placed (orange,
    // joined) and the selected muscle's path points (white), sized by the links.
    const double r = std::max(0.6 * scene_.linkRadius, 1e-3);
    auto dots = [&](const std::vector<Eigen::Vector3d>& points, const render::Color& colour,
                    bool joined) {
        for (const auto& p : points) {
            render::Primitive dot;
            dot.kind = render::PrimitiveKind::Sphere;
            dot.role = render::PrimitiveRole::Joint;
            dot.points = {p};
            dot.radius = r;
            dot.color = colour;
            scene_.primitives.push_back(dot);
        }
        if (joined && points.size() >= 2) {
            render::Primitive line;
            line.kind = render::PrimitiveKind::Polyline;
            line.role = render::PrimitiveRole::Muscle;
            line.points = points;
            line.lineWidth = 3;
            line.color = colour;
            line.lit = false;
            scene_.primitives.push_back(line);
        }
    };
    dots(markers_, render::Color{1.0, 0.55, 0.0}, markersJoined_);
    dots(handles(), render::Color{1.0, 1.0, 1.0}, false);
}

void ViewportWidget::setMarkers(const std::vector<Eigen::Vector3d>& points, bool joined) {
    markers_ = points;
    markersJoined_ = joined;
    redraw();
}

void ViewportWidget::beginPlacement(const QString& prompt) {
    placing_ = true;
    prompt_ = prompt;
    setCursor(Qt::CrossCursor);
    setFocus(Qt::OtherFocusReason);
    redraw();
    update();
}

void ViewportWidget::setPlacementPrompt(const QString& prompt) {
    prompt_ = prompt;
    update();
}

void ViewportWidget::endPlacement() {
    placing_ = false;
    prompt_.clear();
    markers_.clear();
    unsetCursor();
    redraw();
    update();
}

QPointF ViewportWidget::widgetPosition(const Eigen::Vector3d& world) const {
    const QSize s = frameSize();
    const Eigen::Vector3d p = camera_.project(world, s.width(), s.height());
    const qreal dpr = devicePixelRatioF();
    return {p.x() / dpr, p.y() / dpr};
}

bool ViewportWidget::bodyPointAt(const QPoint& position, QString* body,
                                 Eigen::Vector3d* point) const {
    const QString name = objectAt(position);
    const int object = scene_.findObject(name.toStdString());
    if (object < 0 || scene_.objects[object].kind != render::SceneObjectKind::Body) return false;
    const QSize s = frameSize();
    const qreal dpr = devicePixelRatioF();
    const Ray ray = rayThrough(camera_, (position.x() + 0.5) * dpr, (position.y() + 0.5) * dpr,
                               s.width(), s.height());
    const std::optional<Eigen::Vector3d> hit = hitObject(scene_, object, ray);
    if (!hit) return false;
    if (body) *body = name;
    if (point) *point = *hit;
    return true;
}

void ViewportWidget::holdFrames(int ms) {
    if (!hold_->isActive()) hold_->start(ms);
}

void ViewportWidget::releaseFrames() {
    hold_->stop();
    if (!heldFrame_) return;
    heldFrame_ = false;
    requestFrame();
}

void ViewportWidget::requestFrame() {
    if (!session_->hasModel() || !isVisible()) return;
    if (hold_->isActive()) {
        heldFrame_ = true;
        return;
    }
    FrameRequest r;
    r.scene = scene_;
    r.camera = camera_;
    const QSize s = frameSize();
    r.width = s.width();
    r.height = s.height();
    r.options.drawLegend = prefs_->preferences().showLegend;
    // While the camera moves or a simulation plays, draw fast; refine once things settle.
    const bool fast = interacting_ || session_->simulationBorrowed();
    r.options.supersampling = fast ? 1 : 0;
    lastRequestFast_ = fast;
    r.id = ++requested_;
    renderer_->request(std::move(r));
    if (fast) refine_->start();
}

void ViewportWidget::frameAll() {
    if (!session_->hasModel()) return;
    if (!viewName_.isEmpty()) {
        setNamedView(viewName_);
        return;
    }
    render::frameModel(scene_, camera_, aspect());
    cameraSet_ = true;
    requestFrame();
}

double ViewportWidget::framingDistance() const {
    render::Camera framed = camera_;
    render::frameModel(scene_, framed, aspect());
    return framed.distance;
}

double ViewportWidget::minimumDistance() const { return kZoomIn * framingDistance(); }

double ViewportWidget::maximumDistance() const { return kZoomOut * framingDistance(); }

void ViewportWidget::setCamera(const render::Camera& camera) {
    camera_ = camera;
    cameraSet_ = true;
    viewName_.clear();
    requestFrame();
}

bool ViewportWidget::setNamedView(const QString& name) {
    bool ok = false;
    const render::Camera c = render::namedView(scene_, name.toStdString(), aspect(), &ok);
    if (!ok) return false;
    camera_ = c;
    cameraSet_ = true;
    viewName_ = name.toLower();
    requestFrame();
    return true;
}

render::Camera ViewportWidget::cameraFor(int width, int height) const {
    if (viewName_.isEmpty() || width <= 0 || height <= 0) return camera_;
    return render::namedView(scene_, viewName_.toStdString(), static_cast<double>(width) / height);
}

render::Image ViewportWidget::renderImage(int width, int height) const {
    render::RenderOptions options;
    options.drawLegend = prefs_->preferences().showLegend;
    return renderer_->render(scene_, cameraFor(width, height), width, height, options);
}

void ViewportWidget::setHighlight(const QString& objectName) {
    if (objectName.compare(highlight_, Qt::CaseInsensitive) == 0 &&
        objectName.size() == highlight_.size())
        return;
    highlight_ = objectName;
    redraw();
}

QString ViewportWidget::objectAt(const QPoint& position) const {
    if (!session_->hasModel()) return {};
    const QSize s = frameSize();
    const qreal dpr = devicePixelRatioF();
    return QString::fromStdString(renderer_->pick(scene_, camera_, s.width(), s.height(),
                                                  static_cast<int>(position.x() * dpr),
                                                  static_cast<int>(position.y() * dpr)));
}

void ViewportWidget::paintEvent(QPaintEvent*) {
    QPainter p(this);
    const auto& bg = prefs_->preferences().backgroundColor;
    p.fillRect(rect(), QColor::fromRgbF(bg.r, bg.g, bg.b));
    if (!frame_.isNull()) {
        p.setRenderHint(QPainter::SmoothPixmapTransform);
        p.drawImage(rect(), frame_);  // scaled while a resized frame is on its way
        if (!prompt_.isEmpty()) {     // what a click does now, on a band across the top
            const QRect band(0, 0, width(), fontMetrics().height() * 2 + 8);
            p.fillRect(band, QColor(30, 30, 30, 200));
            p.setPen(Qt::white);
            p.drawText(band.adjusted(8, 4, -8, -4),
                       Qt::AlignLeft | Qt::AlignVCenter | Qt::TextWordWrap, prompt_);
        }
        return;
    }
    p.setPen(palette().color(QPalette::PlaceholderText));
    QString text;
    if (!session_->hasModel()) text = tr("No model open.\nFile → Open (Ctrl+O) a body file (.nmcb).");
    else if (!renderer_->valid()) text = tr("The off-screen renderer is not available:\n%1").arg(renderer_->error());
    else text = tr("Drawing…");
    p.drawText(rect(), Qt::AlignCenter, text);
}

bool ViewportWidget::isSettled() const { return isUpToDate() && !lastRequestFast_; }

bool ViewportWidget::isUpToDate() const {
    return session_->hasModel() && requested_ > 0 && shownId_ == requested_ && !heldFrame_;
}

void ViewportWidget::showEvent(QShowEvent* event) {
    QWidget::showEvent(event);
    if (session_->hasModel()) requestFrame();
}

void ViewportWidget::resizeEvent(QResizeEvent* event) {
    QWidget::resizeEvent(event);
    if (!session_->hasModel()) return;
    if (!viewName_.isEmpty() && cameraSet_)
        camera_ = render::namedView(scene_, viewName_.toStdString(), aspect());
    interacting_ = true;
    requestFrame();
}

void ViewportWidget::mousePressEvent(QMouseEvent* event) {
    pressPos_ = lastPos_ = event->position().toPoint();
    dragButton_ = event->button();
    dragged_ = false;
    handle_ = -1;
    if (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ControlModifier) &&
        pushController_ && pushController_->isRunning() && !placing_) {
        QString body;
        Eigen::Vector3d point;
        const int object =
            bodyPointAt(pressPos_, &body, &point) ? scene_.findObject(body.toStdString()) : -1;
        const auto& bodies = session_->snapshot().bodies;
        if (object >= 0 && object < static_cast<int>(bodies.size())) {
            const auto& b = bodies[object];  // scene objects: bodies first, in file order
            pushBody_ = object;
            pushStation_ = b.rotation.transpose() * (point - b.origin);
            pushPlane_ = point;
            pushing_ = pushController_->push(pushBody_, pushStation_, point);
            if (pushing_) {
                setCursor(Qt::ClosedHandCursor);
                event->accept();
                return;
            }
        }
    }
    if (event->button() == Qt::LeftButton && !(event->modifiers() & Qt::ShiftModifier)) {
        // On a handle of the selected muscle: that path point is dragged.
        const auto points = handles();
        double best = 9;  // pixels
        for (int i = 0; i < static_cast<int>(points.size()); ++i) {
            const QPointF d = widgetPosition(points[i]) - event->position();
            const double distance = std::hypot(d.x(), d.y());
            if (distance < best) best = distance, handle_ = i;
        }
        if (handle_ >= 0) ++handleDrags_;
    }
    event->accept();
}

void ViewportWidget::mouseMoveEvent(QMouseEvent* event) {
    if (dragButton_ == Qt::NoButton || !session_->hasModel()) return;
    const QPoint pos = event->position().toPoint();
    if (pushing_) {  // the spring's end: the cursor, in the plane through the point pressed
        const QSize s = frameSize();
        const qreal dpr = devicePixelRatioF();
        const Ray ray = rayThrough(camera_, (pos.x() + 0.5) * dpr, (pos.y() + 0.5) * dpr, s.width(),
                                   s.height());
        if (!pushController_->push(pushBody_, pushStation_,
                                   onViewPlane(ray, pushPlane_, camera_.backward())))
            endPush();  // the run ended under the mouse
        return;
    }
    if (!dragged_ && (pos - pressPos_).manhattanLength() <= kClickSlop) return;
    dragged_ = true;
    if (handle_ >= 0) {  // a path point, in the plane through it facing the camera
        const auto points = handles();
        if (handle_ >= static_cast<int>(points.size())) return;
        const QSize s = frameSize();
        const qreal dpr = devicePixelRatioF();
        const Ray ray = rayThrough(camera_, pos.x() * dpr, pos.y() * dpr, s.width(), s.height());
        emit pathPointDragged(highlight_, handle_,
                              onViewPlane(ray, points[handle_], camera_.backward()), handleDrags_);
        return;
    }
    const QPoint d = pos - lastPos_;
    lastPos_ = pos;
    const bool pan = dragButton_ == Qt::RightButton || dragButton_ == Qt::MiddleButton ||
                     (event->modifiers() & Qt::ShiftModifier);
    if (pan) {
        // Metres per pixel at the target's distance.
        const double scale = 2 * camera_.distance *
                             std::tan(camera_.fieldOfViewDegrees * 3.14159265358979323846 / 360) /
                             std::max(1, height());
        camera_.pan += Eigen::Vector2d(-d.x() * scale, d.y() * scale);
    } else {
        camera_.azimuthDegrees -= d.x() * kOrbitDegreesPerPixel;
        camera_.elevationDegrees =
            std::clamp(camera_.elevationDegrees + d.y() * kOrbitDegreesPerPixel, -89.0, 89.0);
    }
    viewName_.clear();
    interacting_ = true;
    requestFrame();
}

void ViewportWidget::endPush() {
    if (!pushing_) return;
    pushing_ = false;
    if (pushController_) pushController_->endPush();
    unsetCursor();
}

void ViewportWidget::mouseReleaseEvent(QMouseEvent* event) {
    if (pushing_) {
        endPush();
        dragButton_ = Qt::NoButton;
        dragged_ = false;
        return;
    }
    if (placing_ && event->button() == Qt::LeftButton && !dragged_ &&
        dragButton_ == Qt::LeftButton) {
        QString body;
        Eigen::Vector3d point;
        if (bodyPointAt(event->position().toPoint(), &body, &point)) emit pointPlaced(body, point);
        dragButton_ = Qt::NoButton;
        return;
    }
    if (handle_ >= 0) {  // a handle pressed: a drag moved it, a click leaves the selection
        handle_ = -1;
        dragButton_ = Qt::NoButton;
        dragged_ = false;
        return;
    }
    if (event->button() == Qt::LeftButton && !dragged_ && dragButton_ == Qt::LeftButton) {
        const QString name = objectAt(event->position().toPoint());
        setHighlight(name);
        emit objectPicked(name);
    }
    dragButton_ = Qt::NoButton;
    dragged_ = false;
}

void ViewportWidget::keyPressEvent(QKeyEvent* event) {
    if (placing_ && (event->key() == Qt::Key_Return || event->key() == Qt::Key_Enter ||
                     event->key() == Qt::Key_Escape || event->key() == Qt::Key_Backspace)) {
        emit placementKey(event->key() == Qt::Key_Enter ? int(Qt::Key_Return) : event->key());
        event->accept();
        return;
    }
    if (event->key() == Qt::Key_F && event->modifiers() == Qt::NoModifier) {  // as in 3-D editors
        frameAll();
        event->accept();
        return;
    }
    QWidget::keyPressEvent(event);
}

void ViewportWidget::wheelEvent(QWheelEvent* event) {
    if (!session_->hasModel()) return;
    const double notches = event->angleDelta().y() / 120.0;
    const double d = camera_.distance * std::pow(0.88, notches);
    const double lo = minimumDistance(), hi = maximumDistance();
    // Towards the range only: a camera outside it (a model that grew) is not thrown back.
    camera_.distance = notches > 0 ? std::max(d, std::min(lo, camera_.distance))
                                   : std::min(d, std::max(hi, camera_.distance));
    viewName_.clear();
    interacting_ = true;
    requestFrame();
    event->accept();
}

}  // namespace sinew::gui
