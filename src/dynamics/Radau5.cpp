#include "Radau5.h"

#include "OdeStepper.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <utility>

namespace sinew::dynamics {

namespace {

using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXcd;
using Eigen::VectorXd;

// The constants of RADAU5 (Hairer and Wanner's code), whose step-size and Newton controls
// this follows; only the Jacobian reuse threshold differs (below).
constexpr double kRound = 1e-16;
constexpr int kNewtonMax = 7;
constexpr double kSafe = 0.9;
constexpr double kGrowMost = 8, kShrinkMost = 5;  // a new step is within [h/5, 8h]
// The Newton iterations stop when their estimated distance to the solution is below this
// fraction of the error a step may make: Hairer and Wanner find 0.01 to 0.1 works well (IV.8).
// RADAU5's default is min(0.03, sqrt(rtol)), 0.003 at the default accuracy: 0.03 takes 18 %
// fewer evaluations on the tutorial's model, with the same error (its tests hold it as
// they hold every integrator); 0.1 misses those tests.
constexpr double kNewtonTolerance = 0.03;
// The Jacobian is evaluated again after a step whose Newton iterations contracted slower
// than this. RADAU5's default is 0.001; Hairer and Wanner advise 0.1 when a Jacobian is
// costly next to an evaluation, as here: it takes one evaluation per state.
constexpr double kTheta = 0.1;

// Radau IIA with three stages: nodes c1, c2, 1, the inverse of its matrix A, and that
// inverse's eigen-decomposition A^-1 = T L T^-1 with L = [[g, 0, 0], [0, a, b], [0, -b, a]]:
// it splits each Newton system of 3n unknowns into a real one ((g/h) I - J) and a complex one
// (((a - ib)/h) I - J) of n unknowns each (Hairer and Wanner IV.8).
struct RadauIIA {
    double c1 = 0, c2 = 0;
    Eigen::Matrix3d inverseA, T, inverseT;
    double gamma = 0, alpha = 0, beta = 0;
    double e1 = 0, e2 = 0, e3 = 0;  // the error estimate's weights of z1, z2, z3

    RadauIIA() {
        const double s6 = std::sqrt(6.0);
        c1 = (4 - s6) / 10;
        c2 = (4 + s6) / 10;
        Eigen::Matrix3d A;
        A << (88 - 7 * s6) / 360, (296 - 169 * s6) / 1800, (-2 + 3 * s6) / 225,
            (296 + 169 * s6) / 1800, (88 + 7 * s6) / 360, (-2 - 3 * s6) / 225, (16 - s6) / 36,
            (16 + s6) / 36, 1.0 / 9;
        inverseA = A.inverse();
        const Eigen::EigenSolver<Eigen::Matrix3d> eig(inverseA);
        int real = 0, pair = 0;  // the real eigenvalue, and the one of the pair with Im > 0
        for (int i = 0; i < 3; ++i) {
            if (std::abs(eig.eigenvalues()[i].imag()) < std::abs(eig.eigenvalues()[real].imag()))
                real = i;
            if (eig.eigenvalues()[i].imag() > eig.eigenvalues()[pair].imag()) pair = i;
        }
        T.col(0) = eig.eigenvectors().col(real).real();
        T.col(1) = eig.eigenvectors().col(pair).real();
        T.col(2) = eig.eigenvectors().col(pair).imag();
        inverseT = T.inverse();
        const Eigen::Matrix3d L = inverseT * inverseA * T;
        gamma = L(0, 0);
        alpha = L(1, 1);
        beta = L(1, 2);
        e1 = -(13 + 7 * s6) / 3;
        e2 = (-13 + 7 * s6) / 3;
        e3 = -1.0 / 3;
    }
};

const RadauIIA& radau() {
    static const RadauIIA m;
    return m;
}

// Tolerances are Hairer and Wanner's transformation of the one asked (RADAU5's
// rtol' = 0.1 rtol^(2/3)), so that the global error comes out near it; absolute and relative
// alike, Simbody's sense of an accuracy. A step ends on every time asked; the collocation
// polynomial of the last step gives the next step's first guess of its stages.
class Radau5Stepper : public OdeStepper {
public:
    Radau5Stepper(const SimTK::System& system, double accuracy, int stepLimit, double minimumStep)
        : OdeStepper(system),
          tolerance_(0.1 * std::pow(accuracy, 2.0 / 3.0)),
          stepLimit_(stepLimit),
          minimumStep_(minimumStep) {}

    void initialize(const SimTK::State& s) override {
        std::vector<double> y;
        ode_.start(s, y, t_);
        n_ = static_cast<int>(y.size());
        y_ = Eigen::Map<const VectorXd>(y.data(), n_);
        f0_.resize(n_);
        evaluate(y_, t_, f0_);
        z_ = VectorXd::Zero(3 * n_);
        polynomial_ = VectorXd::Zero(4 * n_);
        h_ = std::min(1e-3, maximumStep_ > 0 ? maximumStep_ : 1e-3);
        errorAccepted_ = 1;
        steps_ = 0;
        previous_ = 0;
        rejected_ = false;
        faccon_ = 1;
        theta_ = kTheta;
        jacobian();
        atEnd_ = false;
        endState();
        // A fresh start (a push, a jump): the delayed feedback's past goes on from here.
        if (onStep_) onStep_(ode_.state());
    }

    // Ends a step on t: the samples are points of the trajectory, as accurate as the step
    // ends. (The collocation polynomial between them is of order 3 only: on the tutorial's
    // model it misses by 3e-6 rad where the step ends are within 5e-8 rad.)
    Status stepTo(double target) override {
        int taken = 0;
        while (t_ < target) {
            if (taken >= stepLimit_) return sync(Status::StepLimit);
            if (tryStep(target)) ++taken;
        }
        return sync(Status::Reached);
    }

private:
    void evaluate(const VectorXd& y, double t, VectorXd& f) {
        ode_.evaluate(y.data(), f.data(), t);
        atEnd_ = false;
    }

    // Forward differences about (y_, t_), RADAU5's increments.
    void jacobian() {
        J_.resize(n_, n_);
        VectorXd y = y_, f(n_);
        for (int j = 0; j < n_; ++j) {
            const double delta = std::sqrt(kRound * std::max(1e-5, std::abs(y_[j])));
            y[j] = y_[j] + delta;
            evaluate(y, t_, f);
            J_.col(j) = (f - f0_) / delta;
            y[j] = y_[j];
        }
        jacobianCurrent_ = true;
        jacobianDue_ = false;
        factoredStep_ = 0;
    }

    void factor(double h) {
        if (h == factoredStep_) return;
        const RadauIIA& m = radau();
        real_.compute(MatrixXd::Identity(n_, n_) * (m.gamma / h) - J_);
        complex_.compute(MatrixXcd::Identity(n_, n_) *
                             std::complex<double>(m.alpha / h, -m.beta / h) -
                         J_.cast<std::complex<double>>());
        factoredStep_ = h;
    }

    // The root mean square of v / scale_ (v of n_, or 3 n_ entries for the stages).
    double norm(const VectorXd& v) const {
        if (n_ == 0) return 0;
        double sum = 0;
        for (Eigen::Index i = 0; i < v.size(); ++i) {
            const double q = v[i] / scale_[i % n_];
            sum += q * q;
        }
        return std::sqrt(sum / static_cast<double>(v.size()));
    }

    // The stages' first guess: the last step's polynomial carried on, or nothing to carry.
    void startingStages(double h) {
        if (steps_ == 0) {
            z_.setZero();
            return;
        }
        const RadauIIA& m = radau();
        const double ratio = h / previous_;
        const double at[3] = {m.c1 * ratio, m.c2 * ratio, ratio};
        for (int i = 0; i < 3; ++i) {
            const double s = at[i];
            z_.segment(i * n_, n_) =
                s * (polynomial_.segment(n_, n_) +
                     (s - (m.c2 - 1)) * (polynomial_.segment(2 * n_, n_) +
                                         (s - (m.c1 - 1)) * polynomial_.segment(3 * n_, n_)));
        }
    }

    // A try that failed: the next is shorter by factor (or as suggested), with a Jacobian
    // of this point if the one held is older.
    bool reject(double h, double factor) {
        rejected_ = true;
        h_ = h * factor;
        if (!jacobianCurrent_) jacobian();
        if (!(h_ >= minimumStep_)) throwStepTooSmall("Radau IIA 5", minimumStep_);
        return false;
    }

    // Simplified Newton on the stages z_ (each the change of y over its part of the step).
    // Returns the iterations taken, or 0 (with h_ set for the retry) when they diverge, are
    // too slow, or meet a value that is not finite.
    int solveStages(double h) {
        const RadauIIA& m = radau();
        faccon_ = std::pow(std::max(faccon_, kRound), 0.8);
        theta_ = kTheta;
        double previousChange = 0, previousRate = 0;
        VectorXd stage(n_), f(3 * n_), fi(n_), residual(3 * n_), w(3 * n_), dz(3 * n_);
        const double c[3] = {m.c1, m.c2, 1};
        for (int iteration = 1;; ++iteration) {
            if (iteration > kNewtonMax) return rejectNewton(h, 0.5);
            for (int i = 0; i < 3; ++i) {
                stage = y_ + z_.segment(i * n_, n_);
                evaluate(stage, t_ + c[i] * h, fi);
                f.segment(i * n_, n_) = fi;
            }
            // residual = F - (A^-1 / h) z, then in T's coordinates.
            for (int i = 0; i < 3; ++i) {
                residual.segment(i * n_, n_) = f.segment(i * n_, n_);
                for (int j = 0; j < 3; ++j)
                    residual.segment(i * n_, n_) -= (m.inverseA(i, j) / h) * z_.segment(j * n_, n_);
            }
            for (int i = 0; i < 3; ++i) {
                w.segment(i * n_, n_).setZero();
                for (int j = 0; j < 3; ++j)
                    w.segment(i * n_, n_) += m.inverseT(i, j) * residual.segment(j * n_, n_);
            }
            w.segment(0, n_) = real_.solve(w.segment(0, n_));
            VectorXcd pairRhs(n_);
            pairRhs.real() = w.segment(n_, n_);
            pairRhs.imag() = w.segment(2 * n_, n_);
            const VectorXcd pair = complex_.solve(pairRhs);
            w.segment(n_, n_) = pair.real();
            w.segment(2 * n_, n_) = pair.imag();
            for (int i = 0; i < 3; ++i) {
                dz.segment(i * n_, n_).setZero();
                for (int j = 0; j < 3; ++j)
                    dz.segment(i * n_, n_) += m.T(i, j) * w.segment(j * n_, n_);
            }
            const double change = norm(dz);
            if (!std::isfinite(change)) return rejectNewton(h, 0.5);
            if (iteration > 1 && iteration < kNewtonMax) {
                const double rate = change / previousChange;
                theta_ = iteration == 2 ? rate : std::sqrt(rate * previousRate);
                previousRate = rate;
                if (!(theta_ < 0.99)) return rejectNewton(h, 0.5);
                faccon_ = theta_ / (1 - theta_);
                // Would the iterations left reach the tolerance at this rate?
                const double predicted = faccon_ * change *
                                         std::pow(theta_, kNewtonMax - 1 - iteration) /
                                         kNewtonTolerance;
                if (predicted >= 1) {
                    const double q = std::clamp(predicted, 1e-4, 20.0);
                    return rejectNewton(h,
                                        0.8 * std::pow(q, -1.0 / (4 + kNewtonMax - 1 - iteration)));
                }
            }
            previousChange = std::max(change, kRound);
            z_ += dz;
            if (faccon_ * change <= kNewtonTolerance) return iteration;
        }
    }
    int rejectNewton(double h, double factor) {
        reject(h, factor);
        return 0;
    }

    // One try from t_, no longer than the largest step and ending on horizon if it would
    // reach it. True when accepted.
    bool tryStep(double horizon) {
        if (jacobianDue_) jacobian();
        const RadauIIA& m = radau();
        if (maximumStep_ > 0) h_ = std::min(h_, maximumStep_);
        const double wanted = h_;
        const bool last = t_ + h_ >= horizon;
        const double h = last ? horizon - t_ : h_;
        factor(h);
        scale_ = VectorXd::Constant(n_, tolerance_) + tolerance_ * y_.cwiseAbs();
        startingStages(h);
        const int iterations = solveStages(h);
        if (iterations == 0) return false;

        // The embedded error estimate, filtered through ((g/h) I - J)^-1 (RADAU5's ESTRAD).
        const VectorXd f2 =
            (m.e1 * z_.segment(0, n_) + m.e2 * z_.segment(n_, n_) + m.e3 * z_.segment(2 * n_, n_)) /
            h;
        VectorXd e = real_.solve(f0_ + f2);
        double error = std::max(norm(e), 1e-10);
        if (error >= 1 && (steps_ == 0 || rejected_)) {
            VectorXd f(n_);
            evaluate(y_ + e, t_, f);
            e = real_.solve(f + f2);
            error = std::max(norm(e), 1e-10);
        }
        const double fac =
            std::min(kSafe, kSafe * (1 + 2 * kNewtonMax) / (iterations + 2 * kNewtonMax));
        double quotient = std::clamp(std::pow(error, 0.25) / fac, 1 / kGrowMost, kShrinkMost);
        double hNew = h / quotient;
        if (!(error < 1)) {
            // Not finite: a tenth, as for the first step.
            const bool tenth = steps_ == 0 || !std::isfinite(error);
            return reject(h, tenth ? 0.1 : hNew / h);
        }

        // Accepted. Gustafsson's predictive control from the previous accepted step.
        if (steps_ > 0) {
            const double predictive =
                std::clamp(previous_ / h * std::pow(error * error / errorAccepted_, 0.25) / kSafe,
                           1 / kGrowMost, kShrinkMost);
            quotient = std::max(quotient, predictive);
            hNew = h / quotient;
        }
        errorAccepted_ = std::max(1e-2, error);
        t_ = last ? horizon : t_ + h;
        previous_ = h;
        for (int i = 0; i < n_; ++i) {
            const double z1 = z_[i], z2 = z_[n_ + i], z3 = z_[2 * n_ + i];
            polynomial_[i] = y_[i] + z3;
            polynomial_[n_ + i] = (z2 - z3) / (m.c2 - 1);
            const double ak = (z1 - z2) / (m.c1 - m.c2);
            const double a3 = (ak - z1 / m.c1) / m.c2;
            polynomial_[2 * n_ + i] = (ak - polynomial_[n_ + i]) / (m.c1 - 1);
            polynomial_[3 * n_ + i] = polynomial_[2 * n_ + i] - a3;
        }
        y_ = polynomial_.segment(0, n_);
        evaluate(y_, t_, f0_);
        if (rejected_) hNew = std::min(hNew, h);
        rejected_ = false;
        jacobianCurrent_ = false;
        // A step close to this one keeps the factorisation (and the Jacobian, while the
        // iterations converge fast).
        const double ratio = hNew / h;
        if (theta_ <= kTheta && ratio >= 1 && ratio <= 1.2) hNew = h;
        // Evaluated when the next step starts: until then the working State is the step's
        // end, realised (by f0_'s evaluation) for the samples and the delays to read.
        jacobianDue_ = theta_ > kTheta;
        atEnd_ = true;
        h_ = last ? std::max(hNew, wanted) : hNew;  // the clipped step does not shrink it
        ++steps_;
        // No step goes beyond a time asked, so no step end is ever abandoned: the delays
        // get each one at once.
        if (onStep_) onStep_(endState());
        return true;
    }

    Status sync(Status s) {
        endState();
        return s;
    }
    // The working State at (y_, t_): as left by the last accepted step, or loaded again.
    const SimTK::State& endState() {
        if (!atEnd_) ode_.stateAt(y_.data(), t_);
        atEnd_ = true;
        return ode_.state();
    }

    double tolerance_;
    int stepLimit_;
    double minimumStep_;
    int n_ = 0;
    VectorXd y_, f0_;  // the state at t_, and its derivative
    VectorXd z_;       // the stages, each y's change from the step's start
    // The last step's collocation polynomial in Newton's form through s = 0 (the step's
    // end), c2 - 1, c1 - 1 and -1 (its start): the end, then three coefficients.
    VectorXd polynomial_;
    VectorXd scale_;  // tolerance * (1 + |y|): the weights of the error norms
    MatrixXd J_;
    Eigen::PartialPivLU<MatrixXd> real_;
    Eigen::PartialPivLU<MatrixXcd> complex_;
    double factoredStep_ = 0;  // the h of real_ and complex_, 0 when they are stale
    bool jacobianCurrent_ = false, jacobianDue_ = false, rejected_ = false;
    bool atEnd_ = false;  // the working State is at (y_, t_), realised
    double h_ = 1e-3;
    double errorAccepted_ = 1, faccon_ = 1, theta_ = kTheta;
};

}  // namespace

std::unique_ptr<Stepper> makeRadau5(const SimTK::System& system, double accuracy,
                                    int internalStepLimit, double minimumStep) {
    return std::make_unique<Radau5Stepper>(system, accuracy, internalStepLimit, minimumStep);
}

}  // namespace sinew::dynamics
