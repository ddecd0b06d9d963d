#pragma once
// The activation-pattern study as text: what `sinew patterns` prints and the GUI's log
// shows after Tools > Most Stable Equilibrium.
#include <string>

#include "sinew/analysis/ActivationPatterns.h"

namespace sinew::analysis {

// The quantiles of the rightmost real part the reports give, with their names.
struct ReportedQuantile {
    double q;
    const char* name;
};
inline constexpr ReportedQuantile kReportedQuantiles[] = {
    {0, "min"},    {0.05, "5%"},  {0.25, "25%"}, {0.5, "median"},
    {0.75, "75%"}, {0.95, "95%"}, {1, "max"}};

// The summary: sizes, F6's pattern, the stable fraction, the quantiles, the most stable
// pattern, the refinement and the chosen pattern's forces and activations.
std::string formatPatternStudy(const PatternStudy& study, const std::string& file);

}  // namespace sinew::analysis
