// Snapshot + preferences -> Scene. Slender links read best as capsules along the link (joint
// to the children's joints), so that is the body glyph; bodies without extent fall back to
// their inertia-equivalent ellipsoid.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include "sinew/render/MuscleColoring.h"

#include "sinew/io/Document.h"
#include "sinew/render/Scene.h"

namespace sinew::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDefaultSpecificTension = 225000;  // N/m^2, the body-file default
const Color kHighlightTint{1.0, 0.85, 0.1};

Color scale(const Color& c, double k) { return {c.r * k, c.g * k, c.b * k}; }

Color tinted(const Color& c, bool highlighted) {
    return highlighted ? lerp(c, kHighlightTint, 0.45) : c;
}

struct Bounds {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
    void add(const Eigen::Vector3d& p, double r = 0) {
        lo = lo.cwiseMin(p - Eigen::Vector3d::Constant(r));
        hi = hi.cwiseMax(p + Eigen::Vector3d::Constant(r));
    }
    bool empty() const { return !(lo.x() <= hi.x()); }
};

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// 1, 2 or 5 times a power of ten, near x.
double niceStep(double x) {
    if (!(x > 0)) return 1;
    const double p = std::pow(10.0, std::floor(std::log10(x)));
    const double m = x / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

// Resamples a path uniformly in arc length, keeping its vertices; returns the points and
// each one's fraction of the total length.
void resample(const std::vector<Eigen::Vector3d>& path, int samples,
              std::vector<Eigen::Vector3d>& points, std::vector<double>& fractions) {
    std::vector<double> cumulative(path.size(), 0.0);
    for (std::size_t i = 1; i < path.size(); ++i)
        cumulative[i] = cumulative[i - 1] + (path[i] - path[i - 1]).norm();
    const double total = cumulative.back();
    std::vector<double> at(cumulative);
    for (int k = 1; k < samples; ++k) at.push_back(total * k / samples);
    std::sort(at.begin(), at.end());
    std::vector<double> unique;
    for (double a : at)
        if (unique.empty() || a - unique.back() > total * 1e-6) unique.push_back(a);
    if (unique.back() < total) unique.back() = total;  // keep the exact end
    std::size_t seg = 1;
    for (double a : unique) {
        while (seg + 1 < path.size() && cumulative[seg] < a) ++seg;
        const double len = cumulative[seg] - cumulative[seg - 1];
        const double t = len > 0 ? std::clamp((a - cumulative[seg - 1]) / len, 0.0, 1.0) : 0.0;
        points.push_back(path[seg - 1] + t * (path[seg] - path[seg - 1]));
        fractions.push_back(total > 0 ? a / total : 0.0);
    }
}

}  // namespace

std::vector<Primitive> arrowPrimitives(const Eigen::Vector3d& tail, const Eigen::Vector3d& arrow,
                                       double linkRadius, bool doubleHead, const Color& color) {
    const double length = arrow.norm();
    if (!(length > 0)) return {};
    const Eigen::Vector3d u = arrow / length;
    const double r = 0.45 * linkRadius;
    // The head: a cone 3.5 shaft radii long (two of them for a moment), never more than
    // half the arrow, so that a short arrow is still an arrow.
    const int heads = doubleHead ? 2 : 1;
    const double head = std::min(7.0 * r, 0.5 * length / heads);
    auto tube = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, double ra, double rb) {
        Primitive p;
        p.kind = PrimitiveKind::Tube;
        p.role = PrimitiveRole::Load;
        p.points = {a, b};
        p.radii = {ra, rb};
        p.color = color;
        return p;
    };
    const Eigen::Vector3d tip = tail + arrow;
    const Eigen::Vector3d headBase = tip - heads * head * u;
    std::vector<Primitive> out;
    out.push_back(tube(tail, headBase, r, r));
    for (int k = 0; k < heads; ++k) {
        const Eigen::Vector3d a = headBase + k * head * u;
        out.push_back(tube(a, a + head * u, 2.4 * r, 0.02 * r));
    }
    return out;
}

double fusiformRadius(double rMax, double s) {
    constexpr double tendon = 0.12;
    return rMax * (tendon + (1 - tendon) * std::sin(kPi * std::clamp(s, 0.0, 1.0)));
}

int Scene::findObject(const std::string& name) const {
    const std::string key = io::toLower(name);
    for (std::size_t i = 0; i < objects.size(); ++i)
        if (io::toLower(objects[i].name) == key) return static_cast<int>(i);
    return -1;
}

Scene buildScene(const dynamics::Snapshot& snapshot, const RenderPreferences& prefs,
                 const std::string& highlight) {
    Scene scene;
    scene.background = prefs.backgroundColor;
    const std::string highlightKey = io::toLower(highlight);

    // Extent of everything we know about, to scale glyphs.
    Bounds raw;
    for (const auto& b : snapshot.bodies) {
        for (const Eigen::Vector3d* p : {&b.origin, &b.centerOfMass, &b.jointLocation})
            if (finite(*p)) raw.add(*p);
        for (const auto& c : b.childJointLocations)
            if (finite(c)) raw.add(c);
    }
    for (const auto& m : snapshot.muscles)
        for (const auto& p : m.path)
            if (finite(p)) raw.add(p);
    const double extent = raw.empty() ? 1.0 : std::max((raw.hi - raw.lo).maxCoeff(), 1e-3);
    const double eps = 1e-6 * extent;

    // Body segments first, to choose one link radius for the whole model.
    struct Segment { int body; Eigen::Vector3d a, b; };
    std::vector<Segment> segments;
    std::vector<bool> hasSegment(snapshot.bodies.size(), false);
    for (std::size_t i = 0; i < snapshot.bodies.size(); ++i) {
        const auto& b = snapshot.bodies[i];
        if (!finite(b.jointLocation)) continue;
        for (const auto& c : b.childJointLocations)
            if (finite(c) && (c - b.jointLocation).norm() > eps) {
                segments.push_back({static_cast<int>(i), b.jointLocation, c});
                hasSegment[i] = true;
            }
        if (!hasSegment[i] && finite(b.centerOfMass) &&
            (b.centerOfMass - b.jointLocation).norm() > eps) {
            // A leaf link: from its joint through its centre of mass (a uniform rod).
            segments.push_back({static_cast<int>(i), b.jointLocation,
                                b.jointLocation + 2 * (b.centerOfMass - b.jointLocation)});
            hasSegment[i] = true;
        }
    }
    std::vector<double> lengths;
    for (const auto& s : segments) lengths.push_back((s.b - s.a).norm());
    double linkRadius = 0.02 * extent;
    if (!lengths.empty()) {
        std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
        linkRadius = 0.045 * lengths[lengths.size() / 2];
    }
    scene.linkRadius = linkRadius;

    Bounds model;
    for (const auto& b : snapshot.bodies) scene.objects.push_back({b.name, SceneObjectKind::Body});
    const int firstMuscle = static_cast<int>(scene.objects.size());
    for (const auto& m : snapshot.muscles) scene.objects.push_back({m.name, SceneObjectKind::Muscle});
    auto isHighlighted = [&](int object) {
        return !highlightKey.empty() && io::toLower(scene.objects[object].name) == highlightKey;
    };

    // Bodies.
    for (const auto& s : segments) {
        Primitive p;
        p.kind = PrimitiveKind::Capsule;
        p.role = PrimitiveRole::Body;
        p.points = {s.a, s.b};
        p.radius = linkRadius;
        p.object = s.body;
        p.highlighted = isHighlighted(s.body);
        p.color = tinted(prefs.bodyColor, p.highlighted);
        model.add(s.a, linkRadius);
        model.add(s.b, linkRadius);
        scene.primitives.push_back(std::move(p));
    }
    for (std::size_t i = 0; i < snapshot.bodies.size(); ++i) {
        const auto& b = snapshot.bodies[i];
        if (hasSegment[i] || !finite(b.centerOfMass)) continue;
        Primitive p;
        p.role = PrimitiveRole::Body;
        p.object = static_cast<int>(i);
        p.highlighted = isHighlighted(p.object);
        p.color = tinted(prefs.bodyColor, p.highlighted);
        p.points = {b.centerOfMass};
        // Inertia-equivalent ellipsoid: the uniform solid ellipsoid of the same mass and
        // principal moments, semi-axis a_i^2 = 5/(2m) (I_j + I_k - I_i).
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(b.inertia);
        bool ok = b.mass > 0 && b.inertia.allFinite() && eig.info() == Eigen::Success;
        Eigen::Vector3d semi = Eigen::Vector3d::Zero();
        if (ok) {
            const Eigen::Vector3d I = eig.eigenvalues();
            for (int k = 0; k < 3; ++k) {
                const double sq = 2.5 / b.mass * (I[(k + 1) % 3] + I[(k + 2) % 3] - I[k]);
                semi[k] = std::sqrt(std::max(sq, 0.0));
            }
            ok = semi.maxCoeff() > eps;
        }
        if (ok) {
            // Keep it visible next to the links but never larger than the model.
            const double floor = 0.25 * linkRadius, cap = 0.5 * extent;
            for (int k = 0; k < 3; ++k) semi[k] = std::clamp(semi[k], floor, cap);
            p.kind = PrimitiveKind::Ellipsoid;
            Eigen::Matrix3d rotation = b.rotation.allFinite() ? b.rotation : Eigen::Matrix3d::Identity();
            p.axes = rotation * eig.eigenvectors();
            p.semiAxes = semi;
            model.add(b.centerOfMass, semi.maxCoeff());
        } else {
            p.kind = PrimitiveKind::Sphere;
            p.radius = linkRadius;
            model.add(b.centerOfMass, linkRadius);
        }
        scene.primitives.push_back(std::move(p));
    }
    // Joints: a sphere where each body attaches to its parent. When two joints coincide
    // (a base and its first link) the later body, the one that moves there, owns it.
    std::vector<std::size_t> jointPrimitive;
    for (std::size_t i = 0; i < snapshot.bodies.size(); ++i) {
        const auto& b = snapshot.bodies[i];
        if (!finite(b.jointLocation)) continue;
        const int object = static_cast<int>(i);
        bool merged = false;
        for (std::size_t k : jointPrimitive) {
            Primitive& q = scene.primitives[k];
            if ((q.points[0] - b.jointLocation).norm() <= eps) {
                q.object = object;
                q.highlighted = isHighlighted(object);
                q.color = tinted(scale(prefs.bodyColor, 0.55), q.highlighted);
                merged = true;
            }
        }
        if (merged) continue;
        Primitive p;
        p.kind = PrimitiveKind::Sphere;
        p.role = PrimitiveRole::Joint;
        p.points = {b.jointLocation};
        p.radius = 1.3 * linkRadius;
        p.object = object;
        p.highlighted = isHighlighted(object);
        p.color = tinted(scale(prefs.bodyColor, 0.55), p.highlighted);
        model.add(b.jointLocation, p.radius);
        jointPrimitive.push_back(scene.primitives.size());
        scene.primitives.push_back(std::move(p));
    }
    if (prefs.showBodyFrames) {
        const double axisLength = std::max(
            lengths.empty() ? 0.1 * extent : 0.3 * (segments.empty() ? extent : lengths[lengths.size() / 2]),
            4 * linkRadius);
        for (std::size_t i = 0; i < snapshot.bodies.size(); ++i) {
            const auto& b = snapshot.bodies[i];
            if (!finite(b.origin) || !b.rotation.allFinite()) continue;
            Primitive p;
            p.kind = PrimitiveKind::Lines;
            p.role = PrimitiveRole::BodyFrame;
            p.lit = false;
            p.lineWidth = 2.5;
            p.object = static_cast<int>(i);
            p.highlighted = isHighlighted(p.object);
            const Color axisColors[3] = {{0.85, 0.15, 0.1}, {0.1, 0.65, 0.15}, {0.1, 0.3, 0.9}};
            for (int k = 0; k < 3; ++k) {
                p.points.push_back(b.origin);
                p.points.push_back(b.origin + axisLength * b.rotation.col(k).normalized());
                p.colors.push_back(axisColors[k]);
                model.add(p.points.back());
            }
            scene.primitives.push_back(std::move(p));
        }
    }

    // Muscles.
    const double tension = snapshot.muscleSpecificTension > 0 ? snapshot.muscleSpecificTension
                                                               : kDefaultSpecificTension;
    for (std::size_t i = 0; i < snapshot.muscles.size(); ++i) {
        const auto& m = snapshot.muscles[i];
        std::vector<Eigen::Vector3d> path;
        for (const auto& q : m.path)
            if (finite(q) && (path.empty() || (q - path.back()).norm() > eps)) path.push_back(q);
        if (path.size() < 2) continue;
        Primitive p;
        p.role = PrimitiveRole::Muscle;
        p.object = firstMuscle + static_cast<int>(i);
        p.highlighted = isHighlighted(p.object);
        p.color = tinted(muscleDisplayColor(prefs, m.force, m.activation), p.highlighted);
        const double rMax = m.maxForce > 0 ? std::sqrt(m.maxForce / tension / kPi) : 0.0;
        if (prefs.musclePathVisible || !(rMax > 0)) {
            p.kind = PrimitiveKind::Polyline;
            p.lit = false;
            p.lineWidth = prefs.muscleLineWidth;
            p.points = path;
            for (const auto& q : path) model.add(q);
        } else {
            p.kind = PrimitiveKind::Tube;
            std::vector<double> fractions;
            resample(path, 48, p.points, fractions);
            for (std::size_t k = 0; k < p.points.size(); ++k) {
                p.radii.push_back(fusiformRadius(rMax, fractions[k]));
                model.add(p.points[k], p.radii.back());
            }
        }
        scene.primitives.push_back(std::move(p));
    }

    if (model.empty()) model.add(Eigen::Vector3d::Zero(), 0.5);
    scene.modelMin = model.lo;
    scene.modelMax = model.hi;
    Bounds all = model;

    // Loads: arrows, outside the model's bounds so that the camera does not reframe as a
    // push comes and goes.
    for (const auto& load : snapshot.loads) {
        if (!finite(load.point) || !finite(load.vector)) continue;
        const double scaleNPerM = load.moment ? kMomentArrowScale : kForceArrowScale;
        const Eigen::Vector3d arrow = load.vector / scaleNPerM;
        const double length = arrow.norm();
        if (!(length > eps)) continue;
        const Color color = load.interactive ? kPushArrowColor
                            : load.moment    ? kMomentArrowColor
                                             : kForceArrowColor;
        for (Primitive& p : arrowPrimitives(load.point, arrow, linkRadius, load.moment, color)) {
            for (const auto& q : p.points) all.add(q, linkRadius);
            scene.primitives.push_back(std::move(p));
        }
    }

    // Ground grid: on y = 0, or just below the model when it reaches under y = 0.
    if (prefs.showGrid) {
        const double size = std::max((model.hi - model.lo).maxCoeff(), 1e-3);
        const double step = niceStep(size / 8);
        // Judged on the model's points (joints, centres of mass, muscle points), not on
        // the glyphs' radii, so a base sphere at the origin still stands on y = 0.
        const double lowest = raw.empty() ? model.lo.y() : raw.lo.y();
        const double lift = finite(snapshot.floorOffset) ? snapshot.floorOffset.y() : 0.0;
        const double y =
            lift + (lowest - lift >= -eps
                        ? 0.0
                        : std::min(lowest - lift - 0.05 * size, model.lo.y() - lift - 0.02 * size));
        const Eigen::Vector3d c = 0.5 * (model.lo + model.hi);
        // The lines lie where they would with the floor at rest, moved by the platform's
        // offset, so they slide with it (and its vertical part raises or lowers the grid).
        const Eigen::Vector3d off =
            finite(snapshot.floorOffset) ? snapshot.floorOffset : Eigen::Vector3d::Zero();
        const double cx = off.x() + std::round((c.x() - off.x()) / step) * step;
        const double cz = off.z() + std::round((c.z() - off.z()) / step) * step;
        const int n = static_cast<int>(std::ceil(0.6 * size / step));
        const double half = n * step;
        Primitive g;
        g.kind = PrimitiveKind::Lines;
        g.role = PrimitiveRole::Grid;
        g.lit = false;
        g.lineWidth = 1.25;
        g.color = lerp(prefs.backgroundColor, {0.35, 0.37, 0.40}, 0.22);
        for (int k = -n; k <= n; ++k) {
            g.points.push_back({cx + k * step, y, cz - half});
            g.points.push_back({cx + k * step, y, cz + half});
            g.points.push_back({cx - half, y, cz + k * step});
            g.points.push_back({cx + half, y, cz + k * step});
        }
        for (const auto& q : g.points) all.add(q);
        scene.primitives.push_back(std::move(g));
    }
    scene.sceneMin = all.lo;
    scene.sceneMax = all.hi;

    const MuscleColoringMode mode = muscleColoringMode(prefs);
    if (mode != MuscleColoringMode::Plain) {
        ColorLegend& l = scene.legend;
        l.visible = prefs.showLegend;
        l.lowColor = prefs.muscleColor;
        if (mode == MuscleColoringMode::Force) {
            l.title = "Muscle force";
            l.unit = "N";
            l.low = prefs.lowForceSaturation;
            l.high = prefs.highForceSaturation;
            l.highColor = prefs.saturatedForceColor.color;
        } else {
            l.title = "Muscle activation";
            l.unit = "";
            l.low = 0;
            l.high = 1;
            l.highColor = prefs.saturatedActivationColor.color;
        }
    }
    return scene;
}

}  // namespace sinew::render

namespace sinew::render {

void addGhost(Scene& scene, const Scene& ghost, double opacity, const Color& color) {
    for (const Primitive& g : ghost.primitives) {
        if (g.role != PrimitiveRole::Body && g.role != PrimitiveRole::Joint) continue;
        Primitive p = g;
        p.color = color;
        p.lit = true;
        p.object = -1;
        p.highlighted = false;
        p.opacity = std::clamp(opacity, 0.0, 1.0);
        scene.primitives.push_back(std::move(p));
    }
    scene.modelMin = scene.modelMin.cwiseMin(ghost.modelMin);
    scene.modelMax = scene.modelMax.cwiseMax(ghost.modelMax);
    scene.sceneMin = scene.sceneMin.cwiseMin(ghost.modelMin);
    scene.sceneMax = scene.sceneMax.cwiseMax(ghost.modelMax);
}

}  // namespace sinew::render
