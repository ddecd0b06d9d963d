// libFuzzer target: a body file's bytes through the chain every command takes. Load,
// compile, build the Simulation (makeSimulation's checks), equilibrate with the file's
// EquilibrationType, analyse stability, simulate a little, and save: the saved text must
// load and compile to the same verdict. Any crash, sanitizer report, uncaught exception,
// hang (-timeout) or broken save is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/Stability.h"
#include "sinew/dynamics/MakeSimulation.h"
#include "sinew/dynamics/Simulator.h"
#include "sinew/io/Document.h"
#include "sinew/model/Compiler.h"

using namespace sinew;

namespace {

[[noreturn]] void bug(const char* what, const std::string& detail) {
    std::fprintf(stderr, "fuzz_model: %s\n%s\n", what, detail.c_str());
    __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    io::Document doc;
    io::LoadError loadError;
    if (!doc.loadString(text, "fuzz.nmcb", &loadError)) return 0;
    const model::CompileResult compiled = model::compile(doc);

    // A save keeps what was loaded: the saved text loads and compiles alike.
    io::Document again;
    if (!again.loadString(doc.toString(), "fuzz.nmcb", &loadError))
        bug("the saved text does not load", loadError.message + "\n" + doc.toString());
    if (model::compile(again).ok() != compiled.ok())
        bug("the saved text compiles differently", doc.toString());

    if (!compiled.ok()) return 0;
    model::Diagnostics diagnostics;
    const auto sim = dynamics::makeSimulation(*compiled.model, diagnostics);
    if (!sim) return 0;
    const analysis::EquilibrationResult eq = analysis::equilibrate(*sim);
    // The delay equation's discretisation capped at 64 nodes and 600 unknowns: an input then
    // costs seconds under the sanitizers. A 150 ms delay needs 128 nodes, an eigenproblem of
    // 774 unknowns: 1.6 s in a release build, over the 120 s hang limit here; and a mutated
    // model with many states reached 2500 unknowns at 64 nodes (121 s). The unit tests cover
    // the finer discretisations.
    analysis::StabilityOptions stability;
    stability.delay.maximumNodes = 64;
    stability.delay.maximumUnknowns = 600;
    if (eq.solved()) analysis::analyzeStability(*sim, stability);
    // A short run: a few samples, and few steps per sample, so a stiff model stops quickly.
    dynamics::SimulationSettings settings = dynamics::settingsFrom(compiled.model->parameters);
    settings.duration = 0.02;
    settings.outputInterval = 0.01;
    settings.maxStepsPerInterval = 2000;
    (void)dynamics::Simulator(settings).run(
        *sim);  // a crash or a hang is the finding, not the result
    return 0;
}
