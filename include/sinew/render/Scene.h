#pragma once
// What to draw, computed from a dynamics::Snapshot and the rendering preferences: a flat
// list of primitives in global coordinates (metres, +Y up). No OpenGL here; the
// OffscreenRenderer turns primitives into pixels. Every primitive names the object (body or
// muscle) it belongs to, so a pick can map a pixel back to a name.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "sinew/dynamics/Snapshot.h"
#include "sinew/render/Color.h"
#include "sinew/render/RenderPreferences.h"

namespace sinew::render {

enum class PrimitiveKind {
    Sphere,     // points[0] centre, radius
    Ellipsoid,  // points[0] centre, axes (columns, unit) and semiAxes
    Capsule,    // cylinder points[0] -> points[1] with hemispherical ends, radius
    Tube,       // swept circle along points with one radius per point (fusiform muscles)
    Polyline,   // thick line through points, lineWidth pixels, always unlit
    Lines,      // independent thick segments (points in pairs), lineWidth pixels, unlit
};

// Load: the arrows of the forces and moments acting (perturbations, the mouse push).
enum class PrimitiveRole { Body, Joint, BodyFrame, Muscle, Grid, Load };

// The arrows' fixed scales: a force arrow is |F| / kForceArrowScale metres long, a moment
// arrow |M| / kMomentArrowScale metres.
constexpr double kForceArrowScale = 2.0;   // N per metre
constexpr double kMomentArrowScale = 0.5;  // N m per metre
// Their colours: a perturbation's force, a moment (with a double head), the mouse push.
inline constexpr Color kForceArrowColor{0.95, 0.45, 0.05};
inline constexpr Color kMomentArrowColor{0.60, 0.20, 0.85};
inline constexpr Color kPushArrowColor{0.05, 0.55, 0.95};

struct Primitive {
    PrimitiveKind kind = PrimitiveKind::Sphere;
    PrimitiveRole role = PrimitiveRole::Body;
    std::vector<Eigen::Vector3d> points;
    double radius = 0;                 // Sphere, Capsule
    std::vector<double> radii;         // Tube: one per point
    Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // Ellipsoid
    Eigen::Vector3d semiAxes = Eigen::Vector3d::Zero();  // Ellipsoid
    // Polyline/Lines width in pixels of a 1080-row image; images taller than 1080 rows
    // scale it up so a 4K picture looks like the 1080p one (never below this many pixels).
    double lineWidth = 1;
    std::vector<Color> colors;         // Lines: optional, one per segment (else `color`)
    Color color;
    bool lit = true;                   // shaded (false: exactly `color` on every pixel)
    int object = -1;                   // index into Scene::objects, -1 = not pickable
    bool highlighted = false;          // drawn with an outline by the renderer
    // Below 1: a translucent solid, blended over the opaque picture (ghost poses); never
    // picked or highlighted.
    double opacity = 1;
};

enum class SceneObjectKind { Body, Muscle };

struct SceneObject {
    std::string name;
    SceneObjectKind kind = SceneObjectKind::Body;
};

// A colour ramp to explain muscle colours; present when a saturation colour is enabled.
struct ColorLegend {
    bool visible = false;
    std::string title;        // "Muscle force" or "Muscle activation"
    std::string unit;         // "N" or "" (activation is unitless)
    double low = 0, high = 1;
    Color lowColor, highColor;
};

struct Scene {
    std::vector<Primitive> primitives;
    std::vector<SceneObject> objects;  // bodies (file order) then muscles (file order)
    Color background;
    ColorLegend legend;
    // Bounds of the model (bodies and muscles, not the grid), used to frame cameras.
    Eigen::Vector3d modelMin = Eigen::Vector3d::Zero();
    Eigen::Vector3d modelMax = Eigen::Vector3d::Zero();
    // Bounds of everything, grid included (near/far planes).
    Eigen::Vector3d sceneMin = Eigen::Vector3d::Zero();
    Eigen::Vector3d sceneMax = Eigen::Vector3d::Zero();
    double linkRadius = 0;  // the radius chosen for body capsules (m)

    // Index into objects of the (case-insensitive) name, -1 when absent.
    int findObject(const std::string& name) const;
};

// Bodies: a capsule from each body's joint to each child's joint (a leaf body: from its
// joint through its centre of mass to twice that distance); a body with no extent (e.g. a
// base whose child is attached at its own joint) is drawn as its inertia-equivalent
// ellipsoid. Joints are spheres. Muscles are polylines (MusclePathVisible) or fusiform
// tubes with max radius sqrt(MaxForce / (pi * MuscleSpecificTension)). Every load acting
// (Snapshot::loads) is an arrow (Load role, unpickable, outside the model's bounds) from its
// point along its vector, at the scales above: a shaft and a cone (two cones for a moment,
// along its axis), each a Tube. The grid moves with Snapshot::floorOffset (a moving
// platform). `highlight` names one body or muscle (case-insensitive) to draw tinted and
// outlined.
Scene buildScene(const dynamics::Snapshot& snapshot, const RenderPreferences& prefs,
                 const std::string& highlight = "");

// Adds `ghost`'s bodies and joints to `scene` as translucent solids of one colour and
// `opacity` (0..1), unpickable, e.g. the poses along a mode shape; the bounds grow to hold
// them. Muscles, frames and the grid of `ghost` are left out.
void addGhost(Scene& scene, const Scene& ghost, double opacity, const Color& color);

// An arrow from `tail` to tail + arrow (m, global): a shaft 0.45 linkRadius thick and a
// cone head (two for `doubleHead`), each a Load-role Tube of `color`; none for a zero arrow.
std::vector<Primitive> arrowPrimitives(const Eigen::Vector3d& tail, const Eigen::Vector3d& arrow,
                                       double linkRadius, bool doubleHead, const Color& color);

// The fusiform radius at fraction s (0..1) of the path length for a maximum radius rMax:
// rMax * (e + (1 - e) sin(pi s)) with e = 0.12, so the ends taper to tendon-thin.
double fusiformRadius(double rMax, double s);

}  // namespace sinew::render
