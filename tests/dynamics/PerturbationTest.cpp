// Perturbations against what can be derived: the impulse of a force pulse is the change of
// momentum; a moment pulse and a moving pivot on a pendulum follow the small-angle
// solutions in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <string>

#include "sinew/dynamics/Recording.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"
#include "sinew/io/Document.h"
#include "sinew/model/Compiler.h"

using namespace sinew;
using namespace sinew::dynamics;

namespace {

constexpr double kPi = std::numbers::pi;

model::Model compiled(const std::string& text) {
    io::Document doc;
    io::LoadError err;
    EXPECT_TRUE(doc.loadString(text, "test.nmcb", &err)) << err.message;
    auto r = model::compile(doc);
    EXPECT_TRUE(r.ok()) << r.diagnostics.format();
    return r.ok() ? *r.model : model::Model{};
}

std::string dofXml(const char* name, const char* type, const char* axis, bool locked = false) {
    return std::string("<DegreeOfFreedom Name=\"") + name + "\" Type=\"" + type + "\"><Axis>" +
           axis + "</Axis><Locked>" + (locked ? "true" : "false") + "</Locked></DegreeOfFreedom>";
}

// A free body (three slides, three turns) of 2 kg, centre of mass off its origin, in zero
// gravity, with the perturbations given.
std::string freeBody(const std::string& perturbations) {
    return "<NeuromechanicFile><Environment><Gravity>0 0 0</Gravity><Perturbations>" +
           perturbations +
           "</Perturbations></Environment><Bodies><RigidBody Name=\"box\"><Mass>2</Mass>"
           "<CenterOfMass>0.1 0 0</CenterOfMass><Inertia>0.02 0.03 0.04 0 0 0</Inertia>" +
           dofXml("tx", "Translation", "1 0 0") + dofXml("ty", "Translation", "0 1 0") +
           dofXml("tz", "Translation", "0 0 1") + dofXml("rx", "Rotation", "1 0 0") +
           dofXml("ry", "Rotation", "0 1 0") + dofXml("rz", "Rotation", "0 0 1") +
           "</RigidBody></Bodies></NeuromechanicFile>";
}

// The pendulum of PendulumTest (0.5 kg, centre 0.25 m below a pin about z, Izz m L^2/12),
// hanging from a base whose x translation is locked, with the perturbations given.
constexpr double kMass = 0.5, kCom = 0.25, kIzz = 0.5 * 0.5 * 0.5 / 12.0, kG = 9.80665;
constexpr double kPivotInertia = kIzz + kMass * kCom * kCom;
std::string hangingPendulum(const std::string& perturbations,
                            const std::string& integrator = "RungeKuttaFehlberg78") {
    return "<NeuromechanicFile><Parameters><Integrator>" + integrator +
           "</Integrator></Parameters><Environment><Perturbations>" + perturbations +
           "</Perturbations></Environment><Bodies>"
           "<RigidBody Name=\"base\"><Mass>1</Mass><Inertia>0.1 0.1 0.1 0 0 0</Inertia>" +
           dofXml("basetx", "Translation", "1 0 0", true) +
           "</RigidBody><RigidBody Name=\"link1\"><FrameLocation Parent=\"base\">0 0 0"
           "</FrameLocation><Mass>0.5</Mass><CenterOfMass>0 -0.25 0</CenterOfMass>"
           "<Inertia>0.0104166666666666667 0.0001 0.0104166666666666667 0 0 0</Inertia>" +
           dofXml("link1rz", "Rotation", "0 0 1") + "</RigidBody></Bodies></NeuromechanicFile>";
}

SimulationResult run(Simulation& sim, double duration, double interval, double accuracy) {
    SimulationSettings set = settingsFrom(sim.model().parameters);
    set.duration = duration;
    set.outputInterval = interval;
    set.accuracy = accuracy;
    auto r = Simulator(set).run(sim);
    EXPECT_EQ(r.status, RunStatus::Completed) << r.message;
    return r;
}

// The free body's linear momentum and angular velocity: it slides along the global axes
// first, then turns, so its origin moves at (u_tx, u_ty, u_tz); while it does not turn its
// centre of mass moves with it.
constexpr double kBoxMass = 2;
Eigen::Vector3d linearMomentum(const Simulation& sim) {
    return kBoxMass * Eigen::Vector3d(sim.velocity(0), sim.velocity(1), sim.velocity(2));
}
Eigen::Vector3d angularVelocity(const Simulation& sim) {
    return {sim.velocity(3), sim.velocity(4), sim.velocity(5)};
}

// A force pulse at the centre of mass, along (1, 2, 2)/3 in ground: the momentum changes by
// the pulse's impulse along that direction, and the body does not turn.
void expectImpulseIsMomentum(const std::string& shape, double impulse, double duration) {
    Simulation sim(
        compiled(freeBody("<Perturbation Name=\"push\" Type=\"Force\" Parent=\"ground\">"
                          "<ApplicationDirection>1 2 2</ApplicationDirection>"
                          "<ApplicationPoint Parent=\"box\">0.1 0 0</ApplicationPoint>" +
                          shape + "</Perturbation>")));
    ASSERT_EQ(sim.perturbationCount(), 1);
    const Eigen::Vector3d before = linearMomentum(sim);
    ASSERT_EQ(run(sim, duration, 0.01, 1e-12).status, RunStatus::Completed);
    const Eigen::Vector3d change = linearMomentum(sim) - before;
    const Eigen::Vector3d expected = impulse * Eigen::Vector3d(1, 2, 2) / 3.0;
    std::cout << "[measured] " << shape << ": momentum change " << change.transpose()
              << ", impulse " << expected.transpose() << ", error " << (change - expected).norm()
              << "\n";
    EXPECT_LT((change - expected).norm(), 1e-9 * impulse);
    EXPECT_LT(angularVelocity(sim).norm(), 1e-9 * impulse);
    // All the energy is the centre of mass's: |p|^2 / 2m.
    EXPECT_NEAR(sim.kineticEnergy(), expected.squaredNorm() / (2 * kBoxMass),
                1e-9 * expected.squaredNorm());
}

}  // namespace

TEST(Perturbation, SquarePulseImpulseIsTheChangeOfMomentum) {
    // 5 N for 0.2 s and 3 N for 0.05 s (two rows add up): 1.15 N s.
    expectImpulseIsMomentum(
        "<ShapeParameters Type=\"SquarePulse\">0.1 0.2 5\n0.5 0.05 3</ShapeParameters>", 1.15, 1.0);
}

TEST(Perturbation, GaussianPulseImpulseIsTheChangeOfMomentum) {
    // Peak 4 N, standard deviation 0.05 s, written with the original's Parent spelling:
    // 4 * 0.05 * sqrt(2 pi) N s; the tails beyond 10 deviations are below 1e-21.
    expectImpulseIsMomentum(
        "<ShapeParameters Parent=\"GaussianPulse\">0.5 0.05 4</ShapeParameters>",
        4 * 0.05 * std::sqrt(2 * kPi), 1.0);
}

namespace {

// I theta'' + m g d theta = M(t), M a square pulse of M0 on [t0, t1): with w^2 = m g d / I,
// theta = M0 / (I w^2) [(1 - cos w(t - t0)) - (1 - cos w(t - t1)) H(t - t1)].
void expectMomentPulseResponse(const std::string& start, const std::string& integrator,
                               const std::string& length = "0.2") {
    const double M0 = 1e-4, t0 = std::stod(start), t1 = t0 + std::stod(length);  // as computed
    Simulation sim(compiled(
        hangingPendulum("<Perturbation Name=\"twist\" Type=\"Moment\" Parent=\"link1\">"
                        "<ApplicationDirection>0 0 2</ApplicationDirection>"
                        "<ShapeParameters Type=\"SquarePulse\">" +
                            start + " " + length + " 1e-4</ShapeParameters></Perturbation>",
                        integrator)));
    const auto r = run(sim, 2.0, 0.01, 1e-12);
    const double w = std::sqrt(kMass * kG * kCom / kPivotInertia);
    const double scale = M0 / (kPivotInertia * w * w);
    double worst = 0;
    for (const Sample& s : r.samples) {
        const double t = s.time;
        double theta = t < t0 ? 0 : 1 - std::cos(w * (t - t0));
        if (t >= t1) theta -= 1 - std::cos(w * (t - t1));
        worst = std::max(worst, std::abs(s.positions[1] - scale * theta));
        EXPECT_DOUBLE_EQ(s.perturbations[0], t >= t0 && t < t1 ? M0 : 0.0) << t;
    }
    std::cout << "[measured] moment pulse of " << length << " s from " << start << " s, "
              << integrator << ": worst angle error " << worst << " rad of a peak " << 2 * scale
              << " rad\n";
    // The neglected sin(theta) - theta is theta^3 / 6, ~1e-13 here.
    EXPECT_LT(worst, 1e-7 * scale) << integrator;
}

}  // namespace

TEST(Perturbation, MomentPulseOnAPendulumMatchesTheSmallAngleResponse) {
    expectMomentPulseResponse("0.1", "RungeKuttaFehlberg78");
}

TEST(Perturbation, DenseOutputStepsNeitherAcrossNorOntoAPulsesEdge) {
    // Dormand-Prince 5(4) steps beyond the samples and interpolates; its steps still end on
    // each edge, here between samples (0.105 s and 0.305 s), and its last stage there reads
    // the value from before the edge.
    expectMomentPulseResponse("0.1", "DormandPrince54");
    expectMomentPulseResponse("0.105", "DormandPrince54");
}

TEST(Perturbation, AStepThatStartsOnAnEdgeReadsTheValueAfterIt) {
    // Pulses as long as one output interval, and shorter, between samples: the step from
    // the first edge to the second reads the pulse on at its start and off only at its end.
    for (const char* integrator : {"RungeKuttaFehlberg78", "DormandPrince54", "Radau5"}) {
        expectMomentPulseResponse("0.1", integrator, "0.01");
        expectMomentPulseResponse("0.105", integrator, "0.002");
    }
}

TEST(Perturbation, MovingPivotMatchesTheSmallAngleResponse) {
    // The base slides by D along x on the minimum-jerk ramp x(t) over [t0, t0 + T], then
    // holds. Small angles: theta'' + w^2 theta = -k x''(t), k = m d / I (pivot). x'' is a
    // cubic in t, so theta = P + A cos w(t - t0) + B sin w(t - t0) with the particular
    // P = -k (x'' - x''''/w^2) / w^2 and A, B from rest at t0; after the ramp it swings
    // freely from where the ramp left it.
    const double D = 1e-3, t0 = 0.2, T = 0.4;
    Simulation sim(compiled(hangingPendulum(
        "<Perturbation Name=\"floor\" Type=\"Motion\"><DegreeOfFreedom>basetx</DegreeOfFreedom>"
        "<ShapeParameters Type=\"RampAndHold\">0.2 0.4 1e-3</ShapeParameters></Perturbation>")));
    ASSERT_TRUE(sim.isLocked(0));
    ASSERT_EQ(sim.unlockedDofs(), std::vector<int>{1});
    const auto r = run(sim, 2.0, 0.01, 1e-12);
    const double w = std::sqrt(kMass * kG * kCom / kPivotInertia), k = kMass * kCom / kPivotInertia;
    // x''(r) = D (60 r - 180 r^2 + 120 r^3) / T^2, x'''' = D (-360 + 720 r) / T^4, r = (t - t0)/T.
    auto P = [&](double t) {
        const double r = (t - t0) / T;
        const double a = D * (60 * r - 180 * r * r + 120 * r * r * r) / (T * T);
        const double a2 = D * (-360 + 720 * r) / (T * T * T * T);
        return -k * (a - a2 / (w * w)) / (w * w);
    };
    auto dP = [&](double t) {
        const double r = (t - t0) / T;
        const double a1 = D * (60 - 360 * r + 360 * r * r) / (T * T * T);
        const double a3 = D * 720 / (T * T * T * T * T);
        return -k * (a1 - a3 / (w * w)) / (w * w);
    };
    const double A = -P(t0), B = -dP(t0) / w;
    auto during = [&](double t) {
        return P(t) + A * std::cos(w * (t - t0)) + B * std::sin(w * (t - t0));
    };
    auto rate = [&](double t) {
        return dP(t) - A * w * std::sin(w * (t - t0)) + B * w * std::cos(w * (t - t0));
    };
    const double t1 = t0 + T, q1 = during(t1), v1 = rate(t1);
    auto theta = [&](double t) {
        if (t <= t0) return 0.0;
        if (t <= t1) return during(t);
        return q1 * std::cos(w * (t - t1)) + v1 / w * std::sin(w * (t - t1));
    };
    double worst = 0, peak = 0;
    for (const Sample& s : r.samples) {
        worst = std::max(worst, std::abs(s.positions[1] - theta(s.time)));
        peak = std::max(peak, std::abs(theta(s.time)));
        // The base is where the ramp puts it, and its column says so.
        const double x = s.time <= t0 ? 0
                         : s.time >= t1
                             ? D
                             : model::evaluate(sim.model().perturbations[0], s.time).value;
        EXPECT_NEAR(s.positions[0], x, 1e-15) << s.time;
        EXPECT_DOUBLE_EQ(s.perturbations[0], x) << s.time;
    }
    std::cout << "[measured] moving pivot: worst angle error " << worst << " rad of a peak " << peak
              << " rad\n";
    ASSERT_GT(peak, 1e-4);
    EXPECT_LT(worst, 1e-5 * peak);
    // After the ramp the base is held D along, at rest.
    EXPECT_DOUBLE_EQ(sim.position(0), D);
    EXPECT_EQ(sim.velocity(0), 0.0);
}

TEST(Perturbation, ShapesHaveTheirExactDerivatives) {
    // Central differences of each shape's value agree with its rate and acceleration.
    model::Model m = compiled(hangingPendulum(
        "<Perturbation Name=\"floor\" Type=\"Motion\"><DegreeOfFreedom>basetx</DegreeOfFreedom>"
        "<ShapeParameters Type=\"RampAndHold\">0.2 0.4 0.01</ShapeParameters>"
        "<ShapeParameters Type=\"GaussianPulse\">0.5 0.1 0.02</ShapeParameters>"
        "<ShapeParameters Type=\"SineWave\">1.5 0.3 0.005\n0.5 0 0.001</ShapeParameters>"
        "</Perturbation>"));
    ASSERT_EQ(m.perturbations.size(), 1u);
    const auto& p = m.perturbations[0];
    const double h = 1e-5;
    for (double t : {0.1, 0.25, 0.4, 0.55, 0.7}) {
        const auto v = model::evaluate(p, t), a = model::evaluate(p, t - h),
                   b = model::evaluate(p, t + h);
        EXPECT_NEAR(v.rate, (b.value - a.value) / (2 * h), 1e-8) << t;
        EXPECT_NEAR(v.acceleration, (b.rate - a.rate) / (2 * h), 1e-6) << t;
    }
}

TEST(Perturbation, ValuesAreRecordedAndReadBack) {
    Simulation sim(compiled(hangingPendulum(
        "<Perturbation Name=\"twist\" Type=\"Moment\" Parent=\"link1\">"
        "<ApplicationDirection>0 0 1</ApplicationDirection>"
        "<ShapeParameters Type=\"SineWave\">2 0 0.001</ShapeParameters></Perturbation>")));
    const auto r = run(sim, 0.2, 0.01, 1e-8);
    const Recording rec = makeRecording(sim.model(), r.samples);
    const int c = rec.column("twist_value");
    ASSERT_GE(c, 0);
    EXPECT_EQ(rec.columns.back(), "twist_value");
    EXPECT_DOUBLE_EQ(rec.rows[5][c], 0.001 * std::sin(2 * 2 * kPi * r.samples[5].time));
    std::vector<Sample> back;
    std::string error;
    ASSERT_TRUE(samplesFromRecording(sim.model(), rec, back, &error)) << error;
    EXPECT_EQ(back[5].perturbations[0], rec.rows[5][c]);
    // A recording without the column (made before perturbations) still reads, without them.
    Recording old = rec;
    old.columns.pop_back();
    for (auto& row : old.rows) row.pop_back();
    ASSERT_TRUE(samplesFromRecording(sim.model(), old, back, &error)) << error;
    EXPECT_EQ(back[5].perturbations.size(), 0);
}
