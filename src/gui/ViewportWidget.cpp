#include "ViewportWidget.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QTimer>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "FrameRenderer.h"
#include "ModelSession.h"
#include "PreferencesStore.h"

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
    scene_ = render::buildScene(session_->snapshot(), prefs_->preferences(), highlight_.toStdString());
    if (!cameraSet_) {
        camera_ = render::namedView(scene_, viewName_.toStdString(), aspect());
        cameraSet_ = true;
    }
    requestFrame();
}

void ViewportWidget::requestFrame() {
    if (!session_->hasModel() || !isVisible()) return;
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
        return;
    }
    p.setPen(palette().color(QPalette::PlaceholderText));
    QString text;
    if (!session_->hasModel()) text = tr("No model open.\nFile → Open (Ctrl+O) a body file (.nmcb).");
    else if (!renderer_->valid()) text = tr("The off-screen renderer is not available:\n%1").arg(renderer_->error());
    else text = tr("Drawing…");
    p.drawText(rect(), Qt::AlignCenter, text);
}

bool ViewportWidget::isSettled() const {
    return session_->hasModel() && requested_ > 0 && shownId_ == requested_ && !lastRequestFast_;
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
    event->accept();
}

void ViewportWidget::mouseMoveEvent(QMouseEvent* event) {
    if (dragButton_ == Qt::NoButton || !session_->hasModel()) return;
    const QPoint pos = event->position().toPoint();
    if (!dragged_ && (pos - pressPos_).manhattanLength() <= kClickSlop) return;
    dragged_ = true;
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

void ViewportWidget::mouseReleaseEvent(QMouseEvent* event) {
    if (event->button() == Qt::LeftButton && !dragged_ && dragButton_ == Qt::LeftButton) {
        const QString name = objectAt(event->position().toPoint());
        setHighlight(name);
        emit objectPicked(name);
    }
    dragButton_ = Qt::NoButton;
    dragged_ = false;
}

void ViewportWidget::keyPressEvent(QKeyEvent* event) {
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
