#include "sinew/analysis/PatternReport.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace sinew::analysis {

namespace {

std::string number(double v) {
    if (!std::isfinite(v)) return "-";
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

}  // namespace

std::string formatPatternStudy(const PatternStudy& s, const std::string& file) {
    std::ostringstream o;
    o.precision(4);
    o << "Activation patterns of " << file << ": " << s.computed << " of " << s.patterns.size()
      << " sampled in " << std::setprecision(3) << s.seconds << std::setprecision(4) << " s on "
      << s.threads << " threads\n";
    o << "  the patterns that hold the posture: " << s.muscles.size() << " muscles balance "
      << s.dofs.size() << " DOFs, a polytope of dimension " << s.dimension << "\n";
    o << "  F6's pattern (" << model::toString(s.equilibrium.type)
      << "): max Re(lambda) = " << s.f6.maxRealPart << " 1/s, " << s.f6.unstableModes
      << " unstable modes\n";
    const std::size_t stable = s.stableCount();
    o << "  stable (no UNM or UOM): " << stable << " of " << s.computed << " ("
      << (s.computed ? 100.0 * stable / s.computed : 0.0) << "%)\n";
    o << "  max Re(lambda) (1/s):";
    for (const ReportedQuantile& q : kReportedQuantiles)
        o << (q.q > 0 ? ", " : " ") << q.name << " " << s.quantile(q.q);
    o << "\n";
    if (s.mostStable < s.patterns.size()) {
        const auto& p = s.patterns[s.mostStable];
        o << "  most stable sampled: pattern " << s.mostStable + 1
          << ", max Re(lambda) = " << p.maxRealPart << " 1/s, " << p.unstableModes
          << " unstable modes\n";
    }
    if (!s.refinement.message.empty()) o << "  " << s.refinement.message << "\n";
    if (s.best.solved()) {
        o << "  the chosen pattern (force N, activation):";
        for (const auto& m : s.best.muscles)
            o << "\n    " << m.name << " " << number(m.x) << " N, " << number(m.activation);
        o << "\n";
    }
    if (s.stopped) o << "  stopped before the end: the table holds the patterns finished\n";
    return o.str();
}

}  // namespace sinew::analysis
