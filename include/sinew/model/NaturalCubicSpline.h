#pragma once
// Interpolating cubic spline with prescribed end second derivatives (0, 0 = natural).
// Outside the knots it holds the end value.
#include <vector>

namespace sinew::model {

class NaturalCubicSpline {
public:
    NaturalCubicSpline() = default;
    // x strictly increasing, x.size() == y.size() >= 2 (the compiler checks this first).
    NaturalCubicSpline(std::vector<double> x, std::vector<double> y,
                       double secondDerivativeA = 0, double secondDerivativeB = 0);

    double value(double x) const;
    double derivative(double x) const;
    double secondDerivative(double x) const;  // 0 outside the knots, where the end is held

    const std::vector<double>& knots() const { return x_; }
    const std::vector<double>& values() const { return y_; }
    bool empty() const { return x_.empty(); }

private:
    int interval(double x) const;
    std::vector<double> x_, y_, m_;  // m_: second derivatives at the knots
};

}  // namespace sinew::model
