#include "MujocoComparison.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>

#include "sinew/dynamics/Simulation.h"
#include "sinew/dynamics/Simulator.h"
#include "sinew/model/Compiler.h"

#ifdef SINEW_BENCH_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace sinew::bench {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kEndTime = 1.0;      // s
constexpr double kEqualError = 1e-6;  // rad
const std::string kFolder = std::string(SINEW_BENCH_DIR) + "/models/";

struct Point {
    std::string engine, setting;
    double error = 0;  // max |q_i(1 s) - q_ref,i| over the three joints, rad
    double ms = 0;     // wall time of one run to t = 1 s (best of several)
    long steps = 0;
};

// The best wall time of run() (ms) over repetitions filling about 0.3 s, at least 3.
double bestMs(const std::function<void()>& run) {
    double best = std::numeric_limits<double>::infinity(), total = 0;
    for (int k = 0; k < 3 || (total < 0.3 && k < 2000); ++k) {
        const auto t0 = Clock::now();
        run();
        const double s = std::chrono::duration<double>(Clock::now() - t0).count();
        best = std::min(best, s);
        total += s;
    }
    return best * 1e3;
}

double maxDiff(const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0;
    for (size_t i = 0; i < a.size() && i < b.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
    return a.size() == b.size() ? d : std::numeric_limits<double>::infinity();
}

// Sinew: the final angles of one run (the Simulation reset to its start first).
struct SinewRun {
    std::vector<double> q;
    long steps = 0;
    std::string error;
};
SinewRun runSinew(dynamics::Simulation& sim, const std::string& integrator, double accuracy) {
    dynamics::SimulationSettings s;
    s.duration = kEndTime;
    s.outputInterval = kEndTime;  // the final state only, as MuJoCo's loop
    s.accuracy = accuracy;
    s.integrator = integrator;
    sim.resetToInitialState();
    const dynamics::SimulationResult r = dynamics::Simulator(s).run(sim);
    SinewRun out;
    out.steps = r.steps;
    if (r.status != dynamics::RunStatus::Completed) out.error = r.message;
    for (int i : sim.unlockedDofs()) out.q.push_back(sim.position(i));
    return out;
}

// Time per run at the error 1e-6 rad, interpolated in log-log between the two runs of the
// engine that bracket it on its fastest-for-its-error front; nullopt when none do.
std::optional<double> msAtEqualError(std::vector<Point> points) {
    std::sort(points.begin(), points.end(), [](auto& a, auto& b) { return a.ms < b.ms; });
    std::vector<Point> front;  // each point more accurate than every faster one
    for (const Point& p : points)
        if (p.error > 0 && (front.empty() || p.error < front.back().error)) front.push_back(p);
    for (size_t k = 1; k < front.size(); ++k) {
        const Point &a = front[k - 1], &b = front[k];
        if (a.error >= kEqualError && b.error <= kEqualError) {
            const double u = (std::log(kEqualError) - std::log(a.error)) /
                             (std::log(b.error) - std::log(a.error));
            return std::exp(std::log(a.ms) + u * (std::log(b.ms) - std::log(a.ms)));
        }
    }
    return std::nullopt;
}

std::string sci(double v, const char* format = "%.2e") {
    char text[32];
    std::snprintf(text, sizeof text, format, v);
    return text;
}

}  // namespace

void compareWithMujoco(std::ostream& out, const std::vector<std::string>& integrators) {
#ifndef SINEW_BENCH_MUJOCO
    (void)integrators;
    out << "\nMuJoCo beside Sinew: skipped, this build found no MuJoCo (install Debian's "
           "libmujoco-dev, tools/setup.sh, and configure again)\n";
#else
    const std::string nmcb = kFolder + "three_link_pendulum.nmcb";
    const std::string mjcf = kFolder + "three_link_pendulum.xml";
    model::LoadedModel loaded = model::loadModel(nmcb);
    if (!loaded.compiled.ok()) {
        out << "\nMuJoCo beside Sinew: " << nmcb << " does not compile\n";
        return;
    }
    char message[1000] = "";
    mjModel* mj = mj_loadXML(mjcf.c_str(), nullptr, message, sizeof message);
    if (!mj) {
        out << "\nMuJoCo beside Sinew: " << mjcf << ": " << message << "\n";
        return;
    }
    mjData* data = mj_makeData(mj);
    const int start = mj_name2id(mj, mjOBJ_KEY, "start");
    auto runMujoco = [&](double dt) {
        mj->opt.timestep = dt;
        mj_resetDataKeyframe(mj, data, start);
        const long steps = std::lround(kEndTime / dt);
        for (long k = 0; k < steps; ++k) mj_step(mj, data);
        return std::vector<double>(data->qpos, data->qpos + mj->nq);
    };

    dynamics::Simulation sim(*loaded.compiled.model);
    sim.saveInitialState();
    // The reference: Sinew's default integrator at accuracy 1e-12; MuJoCo's RK4 at
    // dt = 1e-5 s is printed beside it, so a reader sees that the twins are the same system.
    const SinewRun reference = runSinew(sim, "RungeKuttaMerson", 1e-12);
    const std::vector<double> mujocoReference = runMujoco(1e-5);
    std::vector<Point> points;
    for (const double dt : {1e-2, 5e-3, 2.5e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1e-4}) {
        Point p{"MuJoCo RK4", "dt " + sci(dt, "%g") + " s"};
        const std::vector<double> q = runMujoco(dt);
        p.error = maxDiff(q, reference.q);
        p.steps = std::lround(kEndTime / dt);
        p.ms = bestMs([&] { runMujoco(dt); });
        points.push_back(p);
    }
    mj_deleteData(data);
    mj_deleteModel(mj);
    for (const std::string& integrator : integrators)
        for (const double accuracy : {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
            Point p{"Sinew " + integrator, "accuracy " + sci(accuracy, "%g")};
            const SinewRun r = runSinew(sim, integrator, accuracy);
            if (!r.error.empty()) {
                out << "  " << p.engine << " at " << p.setting << ": " << r.error << "\n";
                continue;
            }
            p.error = maxDiff(r.q, reference.q);
            p.steps = r.steps;
            p.ms = bestMs([&] { runSinew(sim, integrator, accuracy); });
            points.push_back(p);
        }

    out << "\nMuJoCo " << mj_versionString() << " beside Sinew: three-link pendulum without "
        << "muscles (tests/bench/models), 20 deg per joint at rest, to t = 1 s\n"
        << "error: max |q(1 s) - q_ref| over the joints, q_ref from Sinew's RungeKuttaMerson at "
        << "accuracy 1e-12 (" << reference.steps << " steps); MuJoCo RK4 at dt 1e-5 s differs "
        << "from it by " << sci(maxDiff(mujocoReference, reference.q)) << " rad\n"
        << "time: best of several runs, in process (Sinew: Simulator::run with one output "
        << "sample at 1 s; MuJoCo: mj_step loop)\n\n";
    char line[160];
    std::snprintf(line, sizeof line, "%-30s %-18s %10s %8s %12s\n", "engine", "setting",
                  "error rad", "steps", "time");
    out << line << std::string(82, '-') << "\n";
    for (const Point& p : points) {
        std::snprintf(line, sizeof line, "%-30s %-18s %10s %8ld %9.3f ms\n", p.engine.c_str(),
                      p.setting.c_str(), sci(p.error).c_str(), p.steps, p.ms);
        out << line;
    }
    std::vector<Point> mujoco;
    for (const Point& p : points)
        if (p.engine == "MuJoCo RK4") mujoco.push_back(p);
    const std::optional<double> mujocoMs = msAtEqualError(mujoco);
    out << "\nAt an error of 1e-6 rad (log-log interpolation): MuJoCo RK4 "
        << (mujocoMs ? sci(*mujocoMs, "%.3f") + " ms" : std::string("n/a")) << "\n";
    for (const std::string& integrator : integrators) {
        std::vector<Point> own;
        for (const Point& p : points)
            if (p.engine == "Sinew " + integrator) own.push_back(p);
        const std::optional<double> ms = msAtEqualError(own);
        out << "  Sinew " << integrator << ": "
            << (ms ? sci(*ms, "%.3f") + " ms" : std::string("n/a (no runs bracket 1e-6)"));
        if (ms && mujocoMs) out << ", ratio Sinew / MuJoCo " << sci(*ms / *mujocoMs, "%.2f");
        out << "\n";
    }
#endif
}

}  // namespace sinew::bench
