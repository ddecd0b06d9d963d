#include "Common.h"

#include <nlohmann/json.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <ostream>
#include <sstream>

#include "sinew/Assert.h"
#include "sinew/dynamics/MakeSimulation.h"
#include "sinew/model/DofSetting.h"
#include "sinew/model/DocumentEdits.h"

namespace sinew::cli {

std::optional<model::LoadedModel> loadForCommand(const std::string& path,
                                                 const std::vector<std::string>& sets,
                                                 std::ostream& err, bool showWarnings) {
    model::LoadedModel loaded = model::loadModel(path);
    auto report = [&](const model::Diagnostics& d) {
        for (const auto& item : d.items())
            if (showWarnings || item.severity == model::Severity::Error) err << item.format() << "\n";
    };
    if (!loaded.compiled.ok()) {
        report(loaded.compiled.diagnostics);
        return std::nullopt;
    }
    if (sets.empty()) {
        report(loaded.compiled.diagnostics);
        return loaded;
    }
    // --set goes through the Document, so the Model (and a later save) sees the posture.
    for (const auto& text : sets) {
        model::DofSetting s;
        std::string e;
        if (!model::parseDofSetting(text, s, &e)) {
            err << "error: --set " << text << ": " << e << "\n";
            return std::nullopt;
        }
        auto ref = loaded.compiled.model->findDof(s.dof);
        if (!ref) {
            err << "error: --set " << text << ": no degree of freedom named '" << s.dof << "'\n";
            return std::nullopt;
        }
        const auto& dof = loaded.compiled.model->dof(*ref);
        SINEW_ASSERT(model::setDofState(*loaded.document, dof.name, s.value, dof.velocity),
                     "a compiled DOF is in its document");
    }
    auto recompiled = model::compile(*loaded.document);
    report(recompiled.diagnostics);
    if (!recompiled.ok()) return std::nullopt;
    loaded.compiled = std::move(recompiled);
    return loaded;
}

std::unique_ptr<dynamics::Simulation> simulationForCommand(const model::Model& model,
                                                           std::ostream& err) {
    model::Diagnostics diagnostics;
    auto sim = dynamics::makeSimulation(model, diagnostics);
    err << diagnostics.format();
    return sim;
}

namespace {
std::atomic<bool> interrupted{false};
extern "C" void onInterrupt(int) { interrupted.store(true); }
}  // namespace

InterruptGuard::InterruptGuard() {
    interrupted.store(false);
    previous_ = std::signal(SIGINT, onInterrupt);
}
InterruptGuard::~InterruptGuard() { std::signal(SIGINT, previous_); }
const std::atomic<bool>& InterruptGuard::flag() const { return interrupted; }

ProgressLine::~ProgressLine() {
    if (shown_) std::fprintf(stderr, "\n");
}

void ProgressLine::update(std::size_t done, std::size_t total) {
    const auto now = std::chrono::steady_clock::now();
    if (done < total && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    shown_ = true;
    std::fprintf(stderr, "\r%s: %zu of %zu%s%s (%3.0f%%)", job_, done, total, *unit_ ? " " : "",
                 unit_, 100.0 * done / total);
}

std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

std::string numberField(double v) {
    if (!std::isfinite(v)) return "";
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

std::string jsonText(const nlohmann::json& j) {
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace sinew::cli
