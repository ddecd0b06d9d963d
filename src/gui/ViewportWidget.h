#pragma once
// The 3-D view: the off-screen renderer's frames of the session's current state, drawn with
// the current preferences. Left drag orbits, right (or middle, or Shift+left) drag pans, the
// wheel zooms; a click picks the body or muscle under the cursor. Redraws whenever the model,
// the state, the preferences or the highlight change.
//
// Building the model: while placing points (beginPlacement) a click on a body reports where
// it hit instead of selecting; the selected muscle's path points are drawn as handles that
// a drag moves (pathPointDragged, in the plane facing the camera).
//
// Pushing: during a run, Ctrl+left drag on a body pulls it with a spring from the point
// pressed to the cursor, in the plane through that point facing the camera
// (SimulationController::push), as MuJoCo's viewer does.
//
// A pose for display only (the Modes dock's animation of a mode) can be drawn instead of the
// session's state (showPose); the session, its Simulation and the Document are not touched.
#include <QImage>
#include <QString>
#include <QWidget>
#include <optional>

#include "sinew/dynamics/Snapshot.h"
#include "sinew/render/Camera.h"
#include "sinew/render/Image.h"
#include "sinew/render/Scene.h"

class QTimer;

namespace sinew::gui {

class FrameRenderer;
class ModelSession;
class PreferencesStore;
class SimulationController;

class ViewportWidget : public QWidget {
    Q_OBJECT
public:
    ViewportWidget(ModelSession* session, PreferencesStore* prefs, QWidget* parent = nullptr);
    ~ViewportWidget() override;

    FrameRenderer* renderer() const { return renderer_; }
    // Where Ctrl+drag pushes go (none: Ctrl+drag orbits like a plain drag).
    void setPushController(SimulationController* controller) { pushController_ = controller; }
    bool isPushing() const { return pushing_; }
    const render::Camera& camera() const { return camera_; }
    void setCamera(const render::Camera& camera);
    // The named view the camera still shows ("default", "front", "side", "top"), or "" once
    // the user has moved the camera.
    const QString& viewName() const { return viewName_; }
    const QString& highlight() const { return highlight_; }
    // The scene of the state shown (what the next frame draws).
    const render::Scene& scene() const { return scene_; }
    // Draws `pose` instead of the session's state until clearPose() (or another file):
    // through the same scene path, so it looks as a state of the model does. `moving`: more
    // poses follow at once (drawn fast, refined when they stop coming).
    void showPose(const dynamics::Snapshot& pose, bool moving);
    void clearPose();
    bool showsPose() const { return pose_.has_value(); }
    // What the view draws: the pose shown, else the session's state.
    const dynamics::Snapshot& shownSnapshot() const;
    // The last frame drawn, and how many have been drawn so far.
    const QImage& frame() const { return frame_; }
    quint64 frameCount() const { return framesShown_; }
    // True when the newest frame asked for is shown and drawn at full quality.
    bool isSettled() const;
    // True when the newest frame asked for is shown, at whatever quality.
    bool isUpToDate() const;
    // Something is being dragged outside the view (a joint's slider): frames are drawn fast,
    // as while the camera moves, until a pause after the last call, then at full quality.
    void noteInteraction() { interacting_ = true; }
    // Live equilibration: the posture about to be drawn is followed by its equilibrium within
    // milliseconds, so frames wait for releaseFrames(), for at most `ms` from the first call
    // (a hold is not extended: a drag whose results never come still shows its postures).
    void holdFrames(int ms);
    void releaseFrames();
    // The pixel size frames are drawn at (the widget size times the device pixel ratio).
    QSize frameSize() const;

    // The camera for an image of width x height: the named view framed for that aspect while
    // the camera still shows one, else the view's own camera.
    render::Camera cameraFor(int width, int height) const;
    // The current view at any size, drawn synchronously (Export Screenshot).
    render::Image renderImage(int width, int height) const;
    // The body or muscle at a widget position, "" for none.
    QString objectAt(const QPoint& position) const;
    // The body at a widget position and the point of its surface there (global); false
    // over anything else.
    bool bodyPointAt(const QPoint& position, QString* body, Eigen::Vector3d* point) const;
    // Where a global point shows, in widget coordinates.
    QPointF widgetPosition(const Eigen::Vector3d& world) const;

    // Point placement: clicks on bodies give pointPlaced; Enter, Escape and Backspace give
    // placementKey; `prompt` is written over the view.
    void beginPlacement(const QString& prompt);
    void setPlacementPrompt(const QString& prompt);
    void endPlacement();
    bool isPlacing() const { return placing_; }
    const QString& placementPrompt() const { return prompt_; }
    // Points drawn over the model (global), joined by a line when `joined`: a path being
    // placed.
    void setMarkers(const std::vector<Eigen::Vector3d>& points, bool joined);
    // The selected muscle's path points (global) as drawn for dragging; empty when none.
    std::vector<Eigen::Vector3d> handles() const;

    // The zoom's range (camera distances, m) around the distance that frames the whole model
    // from the current direction: the model never shrinks to a dot, the camera never goes
    // inside it.
    double minimumDistance() const;
    double maximumDistance() const;
    static constexpr double kZoomIn = 0.2, kZoomOut = 8;  // of the framing distance

public slots:
    // "default", "front", "side", "top"; false for an unknown name.
    bool setNamedView(const QString& name);
    // Frames the whole model from the current direction (View -> Frame All, also on Reset).
    void frameAll();
    void setHighlight(const QString& objectName);
    // Builds the scene again and asks for a frame.
    void redraw();

signals:
    void objectPicked(const QString& name);
    void pointPlaced(const QString& body, const Eigen::Vector3d& global);
    void placementKey(int key);
    // A path point of the selected muscle dragged to `global`; `drag` numbers the drags
    // (the edits of one drag make one undo step).
    void pathPointDragged(const QString& muscle, int index, const Eigen::Vector3d& global,
                          int drag);
    // A frame arrived and is shown.
    void frameShown();
    // The newest frame is shown at full quality (nothing more is on its way).
    void settled();

protected:
    void paintEvent(QPaintEvent* event) override;
    void resizeEvent(QResizeEvent* event) override;
    void showEvent(QShowEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;

private:
    void requestFrame();
    void endPush();
    void addOverlays();  // markers and handles into scene_
    void onModelReplaced();
    double aspect() const;
    double framingDistance() const;

    ModelSession* session_;
    PreferencesStore* prefs_;
    FrameRenderer* renderer_;
    render::Scene scene_;
    render::Camera camera_;
    QString viewName_ = QStringLiteral("default");
    QString highlight_;
    QImage frame_;
    quint64 requested_ = 0, shownId_ = 0, framesShown_ = 0;
    bool lastRequestFast_ = false;
    bool cameraSet_ = false;  // false until the first scene of a model frames it
    QTimer* refine_;          // full-quality frame once interaction pauses
    QTimer* hold_;            // frames held for live equilibration
    bool heldFrame_ = false;  // a frame was asked for while held
    bool interacting_ = false;
    QPoint pressPos_, lastPos_;
    Qt::MouseButton dragButton_ = Qt::NoButton;
    bool dragged_ = false;
    bool placing_ = false;
    QString prompt_;
    std::optional<dynamics::Snapshot> pose_;  // showPose's, drawn instead of the session's
    std::vector<Eigen::Vector3d> markers_;
    bool markersJoined_ = false;
    SimulationController* pushController_ = nullptr;
    bool pushing_ = false;  // a Ctrl+drag push is on
    int pushBody_ = -1;
    Eigen::Vector3d pushStation_ = Eigen::Vector3d::Zero();  // body frame
    Eigen::Vector3d pushPlane_ = Eigen::Vector3d::Zero();    // the point pressed (global)
    int handle_ = -1;      // the handle being dragged
    int handleDrags_ = 0;  // drags so far
};

}  // namespace sinew::gui
