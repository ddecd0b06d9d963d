#include "sinew/model/Perturbation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sinew::model {

namespace {

ShapeValue row(ShapeType type, const NaturalCubicSpline& curve, const std::array<double, 3>& r,
               double t, bool fromLeft) {
    const auto [a, b, c] = r;
    switch (type) {
        case ShapeType::SquarePulse: {
            // Derivatives are zero but at the edges; the compiler keeps it off motions.
            const bool on = fromLeft ? t > a && t <= a + b : t >= a && t < a + b;
            return {on ? c : 0.0, 0, 0};
        }
        case ShapeType::GaussianPulse: {
            const double z = (t - a) / b, g = c * std::exp(-0.5 * z * z);
            return {g, -g * z / b, g * (z * z - 1) / (b * b)};
        }
        case ShapeType::SineWave: {
            const double w = 2 * std::numbers::pi * a, phase = w * t + b;
            return {c * std::sin(phase), c * w * std::cos(phase), -c * w * w * std::sin(phase)};
        }
        case ShapeType::RampAndHold: {
            if (t <= a) return {};
            if (t >= a + b) return {c, 0, 0};
            const double r1 = (t - a) / b, r2 = r1 * r1, r3 = r2 * r1;
            return {c * (10 * r3 - 15 * r3 * r1 + 6 * r3 * r2),
                    c * (30 * r2 - 60 * r3 + 30 * r2 * r2) / b,
                    c * (60 * r1 - 180 * r2 + 120 * r3) / (b * b)};
        }
        case ShapeType::Spline: {
            const double x = (t - a) / b;
            return {c * curve.value(x), c * curve.derivative(x) / b,
                    c * curve.secondDerivative(x) / (b * b)};
        }
    }
    return {};
}

}  // namespace

const char* toString(PerturbationType t) {
    switch (t) {
        case PerturbationType::Force: return "Force";
        case PerturbationType::Moment: return "Moment";
        case PerturbationType::Motion: return "Motion";
    }
    return "Force";
}

ShapeValue evaluate(const PerturbationShape& s, double t, bool fromLeft) {
    ShapeValue sum;
    for (const auto& r : s.rows) {
        const ShapeValue v = row(s.type, s.curve, r, t, fromLeft);
        sum.value += v.value;
        sum.rate += v.rate;
        sum.acceleration += v.acceleration;
    }
    return sum;
}

ShapeValue evaluate(const Perturbation& p, double t, bool fromLeft) {
    ShapeValue sum;
    for (const auto& s : p.shapes) {
        const ShapeValue v = evaluate(s, t, fromLeft);
        sum.value += v.value;
        sum.rate += v.rate;
        sum.acceleration += v.acceleration;
    }
    return sum;
}

std::vector<double> jumpTimes(const Perturbation& p) {
    std::vector<double> out;
    for (const auto& s : p.shapes)
        if (s.type == ShapeType::SquarePulse)
            for (const auto& [a, b, c] : s.rows)
                if (b > 0 && c != 0) {
                    out.push_back(a);
                    out.push_back(a + b);
                }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

}  // namespace sinew::model
