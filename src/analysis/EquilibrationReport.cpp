#include "sinew/analysis/EquilibrationReport.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace sinew::analysis {

namespace {

const std::string kStars(80, '*');
const std::string kUnderscores(80, '_');

std::string printf1(const char* fmt, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

std::string padLeft(const std::string& s, size_t width) {
    return s.size() >= width ? s : std::string(width - s.size(), ' ') + s;
}

// printf's "%width.digitsf" with no "-0.000": a value that prints as zero prints as +0.
// By std::to_chars (the same correctly rounded digits): a large QP's log has tens of
// thousands of numbers, and snprintf was most of `sinew equilibrate`'s time on them.
std::string fixed(double v, int width, int digits) {
    char buf[400];  // the largest double has 309 digits before the point
    const auto [end, ec] =
        std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, digits);
    if (ec != std::errc()) return padLeft("?", static_cast<size_t>(width));
    std::string s(buf, end);
    if (std::isfinite(v) && s[0] == '-' && s.find_first_of("123456789") == std::string::npos)
        s.erase(0, 1);
    return padLeft(s, static_cast<size_t>(width));
}

std::string padRight(const std::string& s, size_t width) {
    return s.size() >= width ? s : s + std::string(width - s.size(), ' ');
}

nlohmann::json number(double v) {
    if (!std::isfinite(v)) return nullptr;
    return v;
}

nlohmann::json vectorJson(const Eigen::VectorXd& v) {
    nlohmann::json a = nlohmann::json::array();
    for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(number(v[i]));
    return a;
}

// A number field of the mode table: 12 wide; "Infinity" the way the seed shows it.
std::string modeField(double v) {
    if (std::isinf(v) && v > 0) return "   Infinity ";
    return padLeft(formatExponent(v, 2), 12);
}

}  // namespace

std::string formatExponent(double v, int digits) {
    if (std::isnan(v)) return "NaN";
    if (std::isinf(v)) return v > 0 ? "Infinity" : "-Infinity";
    if (v == 0) v = 0;  // no "-0.00E+000"
    char fmt[16];
    std::snprintf(fmt, sizeof fmt, "%%.%dE", digits);
    std::string s = printf1(fmt, v);
    const auto e = s.find('E');
    if (e == std::string::npos || e + 2 > s.size()) return s;
    const char sign = s[e + 1];
    const int exponent = std::atoi(s.c_str() + e + 2);
    char tail[16];
    std::snprintf(tail, sizeof tail, "%c%03d", sign, exponent);
    return s.substr(0, e + 1) + tail;
}

std::string formatStatesTable(const std::vector<StateRow>& rows) {
    std::string out;
    out += "Index State                                  Value        Locked\n";
    out += "==== ======================================= ============ ===\n";
    for (const auto& r : rows) {
        out += padRight(std::to_string(r.index), 4) + " " + padLeft(r.name, 39) + " " +
               padLeft(formatExponent(r.value, 3), 11);
        if (r.locked) out += " *";
        out += "\n";
    }
    out += std::string(69, '=') + "\n";
    return out;
}

std::string formatQuadraticProgram(const EquilibrationResult& result) {
    std::string out;
    out += kStars + "\n" + kStars + "\n";
    out += "Minimize:           f = 0.5*([x-x0]'*Q*[x-x0]) + c'*[x-x0]\n";
    out += "Subject to:         Aeq*x = beq\n";
    out += "LB <= x <= UB\n";
    out += "Muscle ------------------------------------- C ------- LB ------ UB ------ X ------\n";
    for (size_t i = 0; i < result.muscles.size(); ++i) {
        const auto& m = result.muscles[i];
        out += padRight(std::to_string(i + 1), 4) + " " + padLeft(m.name, 37) +
               fixed(m.c, 10, 3) + fixed(m.lb, 10, 3) + fixed(m.ub, 10, 3) + fixed(m.x, 10, 3) +
               "\n";
    }
    auto row = [](const Eigen::VectorXd& v) {
        std::string s;
        for (Eigen::Index i = 0; i < v.size(); ++i) s += fixed(v[i], 13, 5);
        return s + "\n";
    };
    out += "------------ F ------------\n";
    out += "f = " + fixed(result.f, 12, 4) + "\n";
    out += "------------ AEQ' ------------\n";
    for (Eigen::Index j = 0; j < result.Aeq.cols(); ++j) out += row(result.Aeq.col(j));
    out += "------------  BEQ ------------\n";
    out += row(result.beq);
    out += "------------ AEQ*X-BEQ ------------\n";
    out += row(result.residual.size() == result.beq.size()
                   ? result.residual
                   : Eigen::VectorXd(Eigen::VectorXd::Zero(result.beq.size())));
    return out;
}

std::string formatStability(const StabilityReport& r) {
    std::string out;
    out += kUnderscores + "\n" + kStars + "\n";
    out += "************************** STABILITY ANALYSIS **********************************\n";
    out += kStars + "\n";
    out += "There are " + std::to_string(r.count(ModeType::RBM)) + " rigid body modes                 (RBM)\n";
    out += std::to_string(r.count(ModeType::POM)) + " pure oscillatory pairs        (POM)\n";
    out += std::to_string(r.count(ModeType::SNM)) + " stable non-oscillatory modes  (SNM)\n";
    out += std::to_string(r.count(ModeType::SOM)) + " stable oscillatory pairs      (SOM)\n";
    out += std::to_string(r.count(ModeType::UNM)) + " UNstable non-oscillatory modes(UNM)\n";
    out += std::to_string(r.count(ModeType::UOM)) + " UNstable oscillatory pairs    (UOM)\n";
    out += kUnderscores + "\n";
    out += "TYPE    EIGENVALUE          DoublingTime      Period   DampingRatio UndmpdNatFre\n";
    out += kUnderscores + "\n";
    for (const auto& m : r.modes) {
        out += std::string(toString(m.type)) + " " + padLeft(formatExponent(m.re, 2), 10) + " + " +
               padLeft(formatExponent(m.im, 2), 10) + "i" + modeField(m.doublingTime) +
               modeField(m.period) + modeField(m.dampingRatio) + modeField(m.naturalFrequency) +
               "\n";
    }
    out += kUnderscores + "\n";
    if (!r.method.empty()) out += "Modes: " + r.method + "\n";
    for (const auto& w : r.warnings) out += "WARNING: " + w + "\n";
    return out;
}

std::string formatEquilibrationLog(const EquilibrationResult& result,
                                   const StabilityReport* stability) {
    std::string out;
    for (const auto& w : result.warnings) out += "WARNING: " + w + "\n";
    out += formatStatesTable(result.statesBefore);
    const bool posed = result.status == EquilibrationStatus::Solved ||
                       result.status == EquilibrationStatus::Infeasible ||
                       result.status == EquilibrationStatus::Failed;
    if (posed && result.Aeq.size() + result.beq.size() > 0) {
        out += formatQuadraticProgram(result);
        // What the numbers are (the seed's block does not say): one line after it.
        std::string columns;
        for (const auto& d : result.dofs) columns += (columns.empty() ? "" : " ") + d;
        out +=
            "Units: C, LB, UB and X are muscle forces (N), f is in N^2; AEQ' is acceleration per "
            "unit force, BEQ and AEQ*X-BEQ are accelerations (rad/s^2, m/s^2 for a translation), "
            "one column per unlocked DOF: " +
            columns + "\n";
    }
    if (!result.solved()) {
        out += result.message + "\n";
        return out;
    }
    out += "Attempting to set muscles and neurons to equilibrium...\n";
    out += formatStatesTable(result.statesAfter);
    if (stability) out += formatStability(*stability);
    return out;
}

nlohmann::json toJson(const StabilityReport& r) {
    nlohmann::json j;
    nlohmann::json counts;
    for (int t = 0; t < kModeTypeCount; ++t) counts[toString(static_cast<ModeType>(t))] = r.counts[t];
    j["counts"] = counts;
    nlohmann::json modes = nlohmann::json::array();
    for (const auto& m : r.modes)
        modes.push_back({{"type", toString(m.type)},
                         {"re", number(m.re)},
                         {"im", number(m.im)},
                         {"doubling_time", number(m.doublingTime)},
                         {"period", number(m.period)},
                         {"damping_ratio", number(m.dampingRatio)},
                         {"natural_frequency", number(m.naturalFrequency)}});
    j["modes"] = modes;
    j["dofs"] = r.dofs;
    j["activation_states"] = r.activationStates;
    j["method"] = r.method;
    nlohmann::json delays = nlohmann::json::array();
    for (const auto& d : r.delayed) delays.push_back(number(d.delay));
    j["delays"] = delays;
    j["discretisation_nodes"] = r.nodes;
    j["max_relative_residual"] = number(r.maxResidual);
    j["converged"] = r.converged;
    j["at_equilibrium"] = r.atEquilibrium;
    j["max_acceleration"] = number(r.maxAcceleration);
    j["tolerance"] = number(r.tolerance);
    j["warnings"] = r.warnings;
    return j;
}

nlohmann::json toJson(const EquilibrationResult& result, const StabilityReport* stability) {
    nlohmann::json j;
    j["status"] = toString(result.status);
    j["message"] = result.message;
    j["type"] = model::toString(result.type);
    j["warnings"] = result.warnings;
    auto states = [](const std::vector<StateRow>& rows) {
        nlohmann::json a = nlohmann::json::array();
        for (const auto& r : rows)
            a.push_back({{"index", r.index},
                         {"name", r.name},
                         {"kind", r.acceleration ? "acceleration" : "velocity"},
                         {"value", number(r.value)},
                         {"locked", r.locked}});
        return a;
    };
    j["states_before"] = states(result.statesBefore);
    j["states_after"] = states(result.statesAfter);
    j["dofs"] = result.dofs;
    nlohmann::json muscles = nlohmann::json::array();
    for (const auto& m : result.muscles)
        muscles.push_back({{"name", m.name},
                           {"neuron", m.neuron},
                           {"q", number(m.q)},
                           {"c", number(m.c)},
                           {"lb", number(m.lb)},
                           {"ub", number(m.ub)},
                           {"x", number(m.x)},
                           {"activation", number(m.activation)},
                           {"synapse", number(m.synapse)},
                           {"feedback", number(m.feedback)},
                           {"outside_output_bounds", m.outsideOutputBounds}});
    j["muscles"] = muscles;
    j["f"] = number(result.f);
    nlohmann::json aeq = nlohmann::json::array();
    for (Eigen::Index r = 0; r < result.Aeq.rows(); ++r) aeq.push_back(vectorJson(result.Aeq.row(r).transpose()));
    j["aeq"] = aeq;
    j["beq"] = vectorJson(result.beq);
    j["residual"] = vectorJson(result.residual);
    j["max_residual"] = number(result.maxResidual);
    j["max_acceleration_after"] = number(result.maxAccelerationAfter);
    j["unbalanced_dofs"] = result.unbalancedDofs;
    j["iterations"] = result.iterations;
    j["ipopt_status"] = result.ipoptStatus;
    j["seconds"] = number(result.seconds);
    j["stability"] = stability ? toJson(*stability) : nlohmann::json(nullptr);
    return j;
}

}  // namespace sinew::analysis
