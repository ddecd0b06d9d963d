#include "sinew/model/NaturalCubicSpline.h"

#include <algorithm>

namespace sinew::model {

// Solves the tridiagonal system for the knot second derivatives m_i with m_0 = A and
// m_{n-1} = B prescribed (Thomas algorithm, O(n)).
NaturalCubicSpline::NaturalCubicSpline(std::vector<double> x, std::vector<double> y,
                                       double secondDerivativeA, double secondDerivativeB)
    : x_(std::move(x)), y_(std::move(y)), m_(x_.size(), 0.0) {
    const size_t n = x_.size();
    if (n < 2) return;
    m_.front() = secondDerivativeA;
    m_.back() = secondDerivativeB;
    if (n == 2) return;
    const size_t k = n - 2;  // unknowns m_1..m_{n-2}
    std::vector<double> diag(k), upper(k), rhs(k);
    for (size_t i = 1; i + 1 < n; ++i) {
        const double h0 = x_[i] - x_[i - 1], h1 = x_[i + 1] - x_[i];
        const size_t r = i - 1;
        diag[r] = 2.0 * (h0 + h1);
        upper[r] = h1;
        rhs[r] = 6.0 * ((y_[i + 1] - y_[i]) / h1 - (y_[i] - y_[i - 1]) / h0);
        if (i == 1) rhs[r] -= h0 * m_.front();
        if (i == n - 2) rhs[r] -= h1 * m_.back();
    }
    // Forward sweep: the sub-diagonal of row r is h0 of knot r+1 = x_[r+1] - x_[r].
    for (size_t r = 1; r < k; ++r) {
        const double lower = x_[r + 1] - x_[r];
        const double w = lower / diag[r - 1];
        diag[r] -= w * upper[r - 1];
        rhs[r] -= w * rhs[r - 1];
    }
    m_[k] = rhs[k - 1] / diag[k - 1];
    for (size_t r = k - 1; r-- > 0;) m_[r + 1] = (rhs[r] - upper[r] * m_[r + 2]) / diag[r];
}

int NaturalCubicSpline::interval(double x) const {
    auto it = std::upper_bound(x_.begin(), x_.end(), x);
    int i = static_cast<int>(it - x_.begin()) - 1;
    return std::clamp(i, 0, static_cast<int>(x_.size()) - 2);
}

double NaturalCubicSpline::value(double x) const {
    if (x_.empty()) return 0.0;
    if (x <= x_.front()) return y_.front();  // hold the end values outside the knots
    if (x >= x_.back()) return y_.back();
    const int i = interval(x);
    const double h = x_[i + 1] - x_[i];
    const double a = (x_[i + 1] - x) / h, b = (x - x_[i]) / h;
    return a * y_[i] + b * y_[i + 1] +
           ((a * a * a - a) * m_[i] + (b * b * b - b) * m_[i + 1]) * h * h / 6.0;
}

double NaturalCubicSpline::derivative(double x) const {
    if (x_.size() < 2 || x <= x_.front() || x >= x_.back()) return 0.0;
    const int i = interval(x);
    const double h = x_[i + 1] - x_[i];
    const double a = (x_[i + 1] - x) / h, b = (x - x_[i]) / h;
    return (y_[i + 1] - y_[i]) / h +
           (-(3 * a * a - 1) * m_[i] + (3 * b * b - 1) * m_[i + 1]) * h / 6.0;
}

double NaturalCubicSpline::secondDerivative(double x) const {
    if (x_.size() < 2 || x <= x_.front() || x >= x_.back()) return 0.0;
    const int i = interval(x);
    const double h = x_[i + 1] - x_[i];
    const double a = (x_[i + 1] - x) / h, b = (x - x_[i]) / h;
    return a * m_[i] + b * m_[i + 1];
}

}  // namespace sinew::model
