// Delayed feedback in the simulation: a pendulum whose muscle's neuron reads its angle and
// angular velocity with delays, against an independent solution by the method of steps.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "TestModels.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"
#include "sinew/physiology/ZajacMuscle.h"

using namespace sinew;
using namespace sinew::dynamics;
using namespace sinew::testing;

namespace {

// The hanging pendulum of TestModels with one muscle from a ground point to a point on
// the rod, its neuron reading the angle (delay 50 ms) and the angular velocity (30 ms),
// with activation dynamics (T = 20 ms).
constexpr double kTheta0 = 0.3, kConstant = 0.2, kGainQ = 0.5, kDelayQ = 0.05;
constexpr double kGainU = 0.08, kDelayU = 0.03, kTimeConstant = 0.02;
const Eigen::Vector3d kOrigin{0.1, 0.05, 0}, kInsertion{0, -0.2, 0};

model::Model feedbackPendulum() {
    model::Model m = pendulum(kTheta0);
    addStandardCurves(m);
    model::Neuron n = neuron("reflex", kConstant);
    n.activationTimeConstant = kTimeConstant;
    n.feedback.push_back(
        {"dof:link1rz.position", {model::SignalKind::DofPosition, 0}, kGainQ, kDelayQ, 0});
    n.feedback.push_back(
        {"dof:link1rz.velocity", {model::SignalKind::DofVelocity, 0}, kGainU, kDelayU, 0});
    m.neurons.push_back(n);
    model::Muscle mu =
        zajac("muscle", 0, 20, 0.25, {{model::kGround, kOrigin, 0}, {0, kInsertion, 0}});
    m.muscles.push_back(mu);
    return m;
}

// The same system written out by hand: y = (theta, omega, a),
//   I theta'' = -m g d sin(theta) + r(theta) F(L, dL/dt, a),  r = -dL/dtheta
//   a' = (clamp(c + gq theta(t - tq) + gu omega(t - tu), 0, 1) - a) / T,
// integrated by the method of steps: classical RK4 with a step dividing both delays, the
// past (held at the initial state before t = 0) read from the steps already taken by
// cubic Hermite interpolation.
class MethodOfSteps {
public:
    explicit MethodOfSteps(const model::Model& m)
        : law_(m.muscles[0].params, m.splines[0].curve, m.splines[1].curve, m.splines[2].curve) {}

    double run(double tEnd, double h) {
        h_ = h;
        y_.clear();
        dy_.clear();
        std::array<double, 3> y{kTheta0, 0, 0};
        y[2] = output(0);  // the activation at rest: the output with the constant past
        const int steps = static_cast<int>(std::lround(tEnd / h));
        y_.push_back(y);
        dy_.push_back(rate(0, y));
        for (int i = 0; i < steps; ++i) {
            const double t = i * h;
            auto add = [](const std::array<double, 3>& a, const std::array<double, 3>& b,
                          double s) {
                return std::array<double, 3>{a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]};
            };
            const auto k1 = dy_.back();
            const auto k2 = rate(t + h / 2, add(y, k1, h / 2));
            const auto k3 = rate(t + h / 2, add(y, k2, h / 2));
            const auto k4 = rate(t + h, add(y, k3, h));
            for (int c = 0; c < 3; ++c) y[c] += h / 6 * (k1[c] + 2 * k2[c] + 2 * k3[c] + k4[c]);
            y_.push_back(y);
            dy_.push_back(rate(t + h, y));
        }
        return y[0];
    }

private:
    // The past: component c at time t <= the last step.
    double past(int c, double t) const {
        if (t <= 0) return c == 0 ? kTheta0 : 0.0;
        const double s = t / h_;
        size_t i = static_cast<size_t>(std::floor(s));
        if (i + 1 >= y_.size()) i = y_.size() - 2;
        const double u = s - static_cast<double>(i);
        const double h00 = 2 * u * u * u - 3 * u * u + 1, h10 = u * u * u - 2 * u * u + u;
        const double h01 = -2 * u * u * u + 3 * u * u, h11 = u * u * u - u * u;
        return h00 * y_[i][c] + h10 * h_ * dy_[i][c] + h01 * y_[i + 1][c] +
               h11 * h_ * dy_[i + 1][c];
    }
    double output(double t) const {
        const double in = kConstant + kGainQ * past(0, t - kDelayQ) + kGainU * past(1, t - kDelayU);
        return std::clamp(in, 0.0, 1.0);
    }
    std::array<double, 3> rate(double t, const std::array<double, 3>& y) const {
        const PendulumSpec p;
        const double th = y[0], om = y[1];
        const Eigen::Vector3d b{-kInsertion.y() * std::sin(th), kInsertion.y() * std::cos(th), 0};
        const Eigen::Vector3d db{-kInsertion.y() * std::cos(th), -kInsertion.y() * std::sin(th), 0};
        const Eigen::Vector3d d = b - kOrigin;
        const double L = d.norm(), dLdq = d.dot(db) / L;
        const double F = law_.force(L, dLdq * om, y[2]);
        const double acc = (-p.mass * kG * p.comDistance * std::sin(th) - dLdq * F) / p.ipivot();
        return {om, acc, (output(t) - y[2]) / kTimeConstant};
    }

    physiology::ZajacMuscle law_;
    double h_ = 0;
    std::vector<std::array<double, 3>> y_, dy_;
};

// A run continued where the last one stopped keeps its delays' past: 0.3 s in two halves
// ends where 0.3 s in one piece does (the settings' integrator, accuracy and interval).
void expectTwoHalvesGiveTheWhole(const model::Model& m, SimulationSettings set) {
    Simulation whole(m), halves(m);
    set.duration = 0.3;
    const SimulationResult once = Simulator(set).run(whole);
    ASSERT_EQ(once.status, RunStatus::Completed) << once.message;
    set.duration = 0.15;
    ASSERT_EQ(Simulator(set).run(halves).status, RunStatus::Completed);
    const SimulationResult twice = Simulator(set).run(halves);
    ASSERT_EQ(twice.status, RunStatus::Completed) << twice.message;
    EXPECT_NEAR(once.samples.back().positions[0], twice.samples.back().positions[0], 1e-8);
}

}  // namespace

TEST(DelayedFeedback, MatchesTheMethodOfStepsAtTwoSeconds) {
    const model::Model m = feedbackPendulum();
    MethodOfSteps ref(m);
    const double coarse = ref.run(2.0, 1e-3), fine = ref.run(2.0, 2.5e-4);
    // RK4: the error of the fine solution is about (coarse - fine) / 255.
    EXPECT_LT(std::abs(coarse - fine), 1e-8) << "the reference itself is not converged";
    Simulation sim(m);
    ASSERT_NEAR(sim.activation(0), kConstant + kGainQ * kTheta0, 1e-15);  // settled at rest
    SimulationSettings set;
    set.duration = 2.0;
    set.outputInterval = 0.1;
    set.accuracy = 1e-10;
    const auto r = Simulator(set).run(sim);
    ASSERT_EQ(r.status, RunStatus::Completed) << r.message;
    const double theta = r.samples.back().positions[0];
    std::printf(
        "[measured] delayed-feedback pendulum at 2 s: Sinew %.12f rad, method of steps "
        "%.12f rad (h = 2.5e-4; h = 1e-3 differs by %.1e), difference %.2e rad, %ld steps\n",
        theta, fine, std::abs(coarse - fine), std::abs(theta - fine), r.steps);
    EXPECT_LT(std::abs(theta - fine), 1e-6);
    // The feedback matters: without its delays the motion differs by far more.
    EXPECT_GT(std::abs(theta - kTheta0), 1e-2);
}

TEST(DelayedFeedback, NeuronOutputsAreRecordedAndThePastStartsConstant) {
    const model::Model m = feedbackPendulum();
    Simulation sim(m);
    SimulationSettings set;
    set.duration = 0.2;
    set.outputInterval = 0.01;
    const auto r = Simulator(set).run(sim);
    ASSERT_EQ(r.status, RunStatus::Completed) << r.message;
    ASSERT_EQ(r.samples[0].outputs.size(), 1);
    // Until the shorter delay has passed, the neuron reads the initial state held constant.
    for (const auto& s : r.samples) {
        if (s.time > kDelayU - 1e-12) break;
        EXPECT_NEAR(s.outputs[0], kConstant + kGainQ * kTheta0, 1e-12) << s.time;
    }
    EXPECT_NE(r.samples.back().outputs[0], r.samples[0].outputs[0]);
    // A run that continues from where the last one stopped keeps its past.
    set.accuracy = 1e-10;
    expectTwoHalvesGiveTheWhole(m, set);
}

TEST(DelayedFeedback, DenseOutputKeepsThePastAndCapsItsSteps) {
    // Dormand-Prince 5(4) steps beyond its samples, Radau IIA 5 ends a step on each; the
    // delays still see every step each keeps, and no step is longer than the shortest
    // delay (30 ms): 2 s need at least 67 steps even at an accuracy where the motion alone
    // would take far fewer.
    const model::Model m = feedbackPendulum();
    MethodOfSteps ref(m);
    const double fine = ref.run(2.0, 2.5e-4);
    for (const char* integrator : {"DormandPrince54", "Radau5"}) {
        SimulationSettings set;
        set.duration = 2.0;
        set.outputInterval = 0.1;
        set.integrator = integrator;
        set.accuracy = 1e-10;
        Simulation sim(m);
        auto r = Simulator(set).run(sim);
        ASSERT_EQ(r.status, RunStatus::Completed) << integrator << ": " << r.message;
        const double theta = r.samples.back().positions[0];
        std::printf(
            "[measured] delayed-feedback pendulum at 2 s, %s at 1e-10: "
            "%.12f rad, %ld steps, difference %.2e rad\n",
            integrator, theta, r.steps, std::abs(theta - fine));
        EXPECT_LT(std::abs(theta - fine), 1e-6) << integrator;
        set.accuracy = 1e-3;
        Simulation loose(m);
        r = Simulator(set).run(loose);
        ASSERT_EQ(r.status, RunStatus::Completed) << integrator << ": " << r.message;
        std::printf("[measured] the same at 1e-3: %ld steps, difference %.2e rad\n", r.steps,
                    std::abs(r.samples.back().positions[0] - fine));
        EXPECT_GE(r.steps, static_cast<long>(std::ceil(2.0 / kDelayU))) << integrator;
        // A run continued where the last one stopped keeps its past, as with the other
        // integrators.
        set.accuracy = 1e-10;
        set.outputInterval = 0.01;
        expectTwoHalvesGiveTheWhole(m, set);
    }
}

TEST(DelayedFeedback, AMousePushStartsDenseOutputAfreshAtTheSample) {
    // The push acts from the output interval after its request: the Simulator starts the
    // integrator again at that sample, inside a step Dormand-Prince 5(4) had already taken
    // beyond it. That step is dropped, from the delays' past too: the run agrees with
    // Runge-Kutta-Merson, which ends a step on every sample. Not closer than ~1e-7 rad:
    // the push's onset and end are kinks the delays carry 30 and 50 ms on, which no error
    // control sees (Runge-Kutta-Merson at 1e-11 and 1e-12 differ by 8e-8 rad); with the
    // dropped step's end left in the past the difference is 2.8e-6 rad. Radau IIA 5 ends a
    // step on every sample, so it has no step to drop; it is held to the same agreement.
    const model::Model m = feedbackPendulum();
    auto run = [&](const char* integrator) {
        Simulation sim(m);
        SimulationSettings set;
        set.duration = 0.6;
        set.outputInterval = 0.01;
        set.accuracy = 1e-11;
        set.integrator = integrator;
        Simulation::Push push;
        push.body = 0;
        push.station = {0, -0.25, 0};
        push.target = {0.15, -0.2, 0};
        const auto r = Simulator(set).run(sim, nullptr, [&](const Sample& s) {
            if (std::abs(s.time - 0.2) < 1e-9) sim.requestPush(push);
            if (std::abs(s.time - 0.35) < 1e-9) sim.requestPush(std::nullopt);
        });
        EXPECT_EQ(r.status, RunStatus::Completed) << integrator << ": " << r.message;
        return r;
    };
    const auto merson = run("RungeKuttaMerson");
    for (const char* integrator : {"DormandPrince54", "Radau5"}) {
        const auto dense = run(integrator);
        ASSERT_EQ(dense.samples.size(), merson.samples.size());
        double worst = 0;
        for (size_t i = 0; i < dense.samples.size(); ++i)
            worst = std::max(
                worst, std::abs(dense.samples[i].positions[0] - merson.samples[i].positions[0]));
        // The push moved the pendulum.
        Simulation still(m);
        SimulationSettings set;
        set.duration = 0.6;
        set.accuracy = 1e-11;
        const double unpushed = Simulator(set).run(still).samples.back().positions[0];
        std::printf(
            "[measured] pushed delayed-feedback pendulum: %s and "
            "Runge-Kutta-Merson differ by at most %.2e rad (%ld and %ld steps); the push "
            "moved it by %.2e rad\n",
            integrator, worst, dense.steps, merson.steps,
            std::abs(dense.samples.back().positions[0] - unpushed));
        EXPECT_GT(std::abs(dense.samples.back().positions[0] - unpushed), 1e-3) << integrator;
        EXPECT_LT(worst, 1e-6) << integrator;
    }
}
