#include "sinew/analysis/ModeShape.h"

#include <cmath>
#include <complex>
#include <sstream>

namespace sinew::analysis {

Eigen::VectorXd ModeMotion::offsets(double s) const {
    if (oscillatory) return (positions * std::polar(1.0, s)).real();
    return positions.real() * s;
}

std::vector<Eigen::VectorXd> ModeMotion::poses(int count) const {
    std::vector<Eigen::VectorXd> out;
    if (oscillatory) {
        for (int j = 0; j < count; ++j) out.push_back(offsets(2 * M_PI * j / count));
        return out;
    }
    const int half = (count + 1) / 2;  // -1 .. -1/half, 1/half .. 1
    for (int k = -half; k <= half; ++k)
        if (k != 0) out.push_back(offsets(static_cast<double>(k) / half));
    return out;
}

bool modeMotion(const StabilityReport& report, int index, double amplitude, ModeMotion& out,
                std::string* error) {
    const int count = static_cast<int>(report.modes.size());
    if (count == 0) {
        if (error) *error = "the stability report has no modes";
        return false;
    }
    if (index < 0 || index >= count) {
        if (error)
            *error = "there is no mode " + std::to_string(index + 1) +
                     ": the table has modes 1 to " + std::to_string(count);
        return false;
    }
    const Mode& m = report.modes[index];
    const auto n = static_cast<Eigen::Index>(report.dofs.size());
    if (m.shape.size() < n || n == 0) {
        if (error) *error = "mode " + std::to_string(index + 1) + " has no shape";
        return false;
    }
    Eigen::VectorXcd p = m.shape.head(n);
    // A real mode's shape is real up to rounding: drop the imaginary noise.
    const bool oscillatory = m.im != 0;
    if (!oscillatory) p = p.real().cast<std::complex<double>>();
    const double largest = p.cwiseAbs().maxCoeff();
    if (!(largest > 0)) {
        if (error)
            *error = "mode " + std::to_string(index + 1) +
                     " moves no DOF (it lives in the activations alone)";
        return false;
    }
    out.dofs = report.dofs;
    out.positions = p * (amplitude / largest);
    out.oscillatory = oscillatory;
    return true;
}

std::string describeMode(const StabilityReport& report, int index) {
    const Mode& m = report.modes.at(static_cast<size_t>(index));
    std::ostringstream s;
    s.precision(4);
    s << "Mode " << index + 1 << " of " << report.modes.size() << ": " << toString(m.type)
      << ", lambda = " << m.re;
    if (m.im != 0) s << (m.im > 0 ? " + " : " - ") << std::abs(m.im) << "i";
    s << " 1/s";
    if (std::isfinite(m.doublingTime))
        s << (m.doublingTime > 0 ? ", doubling time " : ", halving time ")
          << std::abs(m.doublingTime) << " s";
    if (std::isfinite(m.period)) s << ", period " << m.period << " s";
    return s.str();
}

}  // namespace sinew::analysis
