#include "TableReporter.h"

#include "sinew/io/AtomicFile.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

namespace sinew::bench {
namespace {

// Targets from the performance brief (docs/performance.md).
struct Target {
    enum Kind { MaxMs, MinRtf } kind;
    double value;
};
const std::map<std::string, Target>& targets() {
    static const std::map<std::string, Target> t = {
        // Issue 17: F6 under 1 ms and 20 ms; 100x real time on the tutorial's model and
        // 50x on the 10-link chain, with the integrator docs/simulating.md chooses for
        // models with muscles (Radau IIA 5); start-up as whole processes.
        {"equilibrate_stability/ten_muscle", {Target::MaxMs, 1}},
        {"equilibrate_stability/chain_100", {Target::MaxMs, 20}},
        {"simulate/ten_muscle", {Target::MinRtf, 200}},
        {"simulate_radau5/ten_muscle", {Target::MinRtf, 100}},
        {"simulate_radau5/chain_10", {Target::MinRtf, 50}},
        {"process_check/ten_muscle", {Target::MaxMs, 20}},
        {"process_equilibrate/ten_muscle", {Target::MaxMs, 40}},
        {"process_gui_screenshot/ten_muscle", {Target::MaxMs, 1000}},
        // 441 postures at 1000 per second; 10 000 patterns in 20 s (issue 16).
        {"atlas/ten_muscle", {Target::MaxMs, 441}},
        {"patterns/ten_muscle", {Target::MaxMs, 20000}},
        {"render_1080p_png/ten_muscle", {Target::MaxMs, 150}},
        {"render_720p/ten_muscle", {Target::MaxMs, 33}},
        {"render_720p_moving/ten_muscle", {Target::MaxMs, 33}},
        {"live_drag_720p/ten_muscle", {Target::MaxMs, 50}},
    };
    return t;
}

double toMs(double t, benchmark::TimeUnit unit) {
    switch (unit) {
        case benchmark::kNanosecond: return t * 1e-6;
        case benchmark::kMicrosecond: return t * 1e-3;
        case benchmark::kMillisecond: return t;
        case benchmark::kSecond: return t * 1e3;
    }
    return t;
}

std::string format(const char* fmt, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

// Three significant figures, never scientific: 0.0123, 1.23, 123, 12300.
std::string sig3(double v) {
    if (!(v > 0)) return format("%.3g", v);
    const int digits = std::max(0, 2 - static_cast<int>(std::floor(std::log10(v))));
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

std::string pad(std::string s, size_t width) {
    if (s.size() < width) s.append(width - s.size(), ' ');
    return s;
}
std::string padLeft(const std::string& s, size_t width) {
    return s.size() < width ? std::string(width - s.size(), ' ') + s : s;
}

// "family/model" -> {family, model}.
std::pair<std::string, std::string> split(const std::string& name) {
    const auto slash = name.find('/');
    if (slash == std::string::npos) return {name, ""};
    return {name.substr(0, slash), name.substr(slash + 1)};
}

std::string readFirst(const char* path, const std::string& key) {
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);)
        if (line.rfind(key, 0) == 0) {
            const auto colon = line.find(':');
            std::string v = colon == std::string::npos ? line : line.substr(colon + 1);
            v.erase(0, v.find_first_not_of(" \t"));
            return v;
        }
    return "";
}

// The figures of earlier runs: name -> {ms, rtf (-1: none)}.
using History = std::map<std::string, std::pair<double, double>>;

History readHistory(const std::string& path) {
    History h;
    std::ifstream in(path);
    for (std::string line; std::getline(in, line);) {
        std::istringstream fields(line);
        std::string name;
        double ms = 0, rtf = -1;
        if (std::getline(fields, name, '\t') && fields >> ms >> rtf && ms > 0) h[name] = {ms, rtf};
    }
    return h;
}

// The previous run's figure where this one differs by more than 5 %: its RTF for a
// simulation, else its time.
std::string previousFigure(const History& h, const std::string& name, double ms, double rtf) {
    const auto it = h.find(name);
    if (it == h.end()) return "";
    const auto [oldMs, oldRtf] = it->second;
    if (std::abs(ms / oldMs - 1) <= 0.05) return "";
    return rtf >= 0 && oldRtf >= 0 ? sig3(oldRtf) + "x" : sig3(oldMs) + " ms";
}

}  // namespace

std::string cpuModel() {
    const std::string m = readFirst("/proc/cpuinfo", "model name");
    const std::string mhz = readFirst("/proc/cpuinfo", "cpu MHz");
    return (m.empty() ? std::string("unknown CPU") : m) +
           (mhz.empty() ? "" : " at " + format("%.0f", std::atof(mhz.c_str())) + " MHz");
}

std::string memoryTotal() {
    const std::string kb = readFirst("/proc/meminfo", "MemTotal");
    if (kb.empty()) return "unknown";
    return format("%.1f GiB", std::atof(kb.c_str()) / (1024.0 * 1024.0));
}

std::string loadAverage() {
    std::ifstream in("/proc/loadavg");
    std::string a, b, c;
    in >> a >> b >> c;
    return a + " " + b + " " + c;
}

bool TableReporter::ReportContext(const Context&) {
    loadBefore_ = loadAverage();
    std::cerr << "Running the Sinew benchmarks (load average " << loadBefore_ << ")...\n";
    return true;
}

void TableReporter::ReportRuns(const std::vector<Run>& runs) {
    for (const Run& run : runs) {
        if (run.run_type != Run::RT_Iteration) continue;
        Row row;
        row.name = run.benchmark_name();
        if (const auto slash = row.name.find("/iterations:"); slash != std::string::npos)
            row.name.erase(slash);
        if (const auto rt = row.name.find("/real_time"); rt != std::string::npos) row.name.erase(rt);
        if (const auto mt = row.name.find("/manual_time"); mt != std::string::npos)
            row.name.erase(mt);
        row.iterations = static_cast<long>(run.iterations);
        if (run.error_occurred) {
            row.error = run.error_message;
        } else {
            row.ms = toMs(run.GetAdjustedRealTime(), run.time_unit);
            if (auto it = run.counters.find("rtf"); it != run.counters.end()) row.rtf = it->second;
            if (auto it = run.counters.find("model_s"); it != run.counters.end())
                row.modelSeconds = it->second;
            if (row.name.rfind("render", 0) == 0 && row.ms > 0) row.fps = 1000.0 / row.ms;
        }
        std::cerr << "  " << pad(row.name, 36)
                  << (row.error.empty() ? sig3(row.ms) + " ms" : "ERROR: " + row.error) << "\n";
        rows_.push_back(row);
    }
}

void TableReporter::Finalize() {
    std::ostream& out = GetOutputStream();
    out << "Sinew benchmarks: " << std::thread::hardware_concurrency() << " CPUs, " << cpuModel()
        << ", " << memoryTotal() << " RAM; load average " << loadBefore_ << " before, "
        << loadAverage() << " after\n\n";
    const size_t w = 36;
    History history = history_.empty() ? History{} : readHistory(history_);
    out << pad("benchmark", w) << padLeft("time", 12) << padLeft("iters", 7) << padLeft("RTF", 10)
        << padLeft("fps", 8) << padLeft("previous", 11) << "  target\n";
    out << std::string(w + 12 + 7 + 10 + 8 + 11 + 24, '-') << "\n";
    for (const Row& r : rows_) {
        out << pad(r.name, w);
        if (!r.error.empty()) {
            out << "  ERROR: " << r.error << "\n";
            continue;
        }
        out << padLeft(sig3(r.ms) + " ms", 12) << padLeft(std::to_string(r.iterations), 7)
            << padLeft(r.rtf >= 0 ? sig3(r.rtf) : "", 10)
            << padLeft(r.fps >= 0 ? sig3(r.fps) : "", 8)
            << padLeft(previousFigure(history, r.name, r.ms, r.rtf), 11);
        if (auto it = targets().find(r.name); it != targets().end()) {
            const Target& t = it->second;
            const bool met = t.kind == Target::MaxMs ? r.ms < t.value : r.rtf >= t.value;
            out << "  " << (t.kind == Target::MaxMs ? "< " + sig3(t.value) + " ms" : ">= " + sig3(t.value) + "x")
                << (met ? "  met" : "  MISSED");
        }
        if (r.modelSeconds > 0 && r.modelSeconds != 1.0) out << "  (" << r.modelSeconds << " model s)";
        out << "\n";
    }
    if (!history_.empty()) {
        // This run's figures replace the ones they measured again; the others stay.
        for (const Row& r : rows_)
            if (r.error.empty() && r.ms > 0) history[r.name] = {r.ms, r.rtf};
        std::ostringstream text;
        text.precision(6);
        for (const auto& [name, figures] : history)
            text << name << '\t' << figures.first << '\t' << figures.second << '\n';
        std::string error;
        if (!io::writeFileAtomically(history_, text.str(), &error))
            std::cerr << "sinew_bench: could not keep the figures for the next run: " << error
                      << "\n";
        else
            out << "\n(previous: the figure of the last run on this machine, " << history_
                << ", where this one differs by more than 5 %)\n";
    }

    // Growth with N: least-squares slope of log(time) on log(N) over the chains; for
    // simulations, time per model second.
    std::map<std::string, std::vector<std::pair<double, double>>> points;
    for (const Row& r : rows_) {
        if (!r.error.empty() || !(r.ms > 0)) continue;
        const auto [family, model] = split(r.name);
        if (model.rfind("chain_", 0) != 0) continue;
        const double n = std::atof(model.c_str() + 6);
        const double t = r.modelSeconds > 0 ? r.ms / r.modelSeconds : r.ms;
        points[family].push_back({std::log(n), std::log(t)});
    }
    if (points.empty()) return;
    out << "\nGrowth with the number of links N (chains N = 10, 30, 100; time ~ N^k, least squares"
           " over all chains and between the two longest; simulations per model second):\n";
    for (auto& [family, p] : points) {
        if (p.size() < 2) continue;
        std::sort(p.begin(), p.end());
        double sx = 0, sy = 0, sxx = 0, sxy = 0;
        for (const auto& [x, y] : p) sx += x, sy += y, sxx += x * x, sxy += x * y;
        const double n = static_cast<double>(p.size());
        const double k = (n * sxy - sx * sy) / (n * sxx - sx * sx);
        const auto& a = p[p.size() - 2];
        const auto& b = p.back();
        const double local = (b.second - a.second) / (b.first - a.first);
        out << "  " << pad(family, 24) << "k = " << format("%.2f", k) << "   (N = "
            << format("%.0f", std::exp(a.first)) << " to " << format("%.0f", std::exp(b.first))
            << ": " << format("%.2f", local) << ")\n";
    }
}

}  // namespace sinew::bench
