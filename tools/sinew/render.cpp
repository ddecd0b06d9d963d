// sinew render FILE -o OUT.png: a picture of the model at its posture, from the same
// off-screen renderer the GUI's viewport and screenshots use.
#include <iostream>

#include "Command.h"
#include "Common.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/dynamics/Simulation.h"
#include "sinew/render/Camera.h"
#include "sinew/render/OffscreenRenderer.h"
#include "sinew/render/Png.h"
#include "sinew/render/RenderPreferences.h"
#include "sinew/render/Scene.h"

namespace sinew::cli {
namespace {

struct RenderCommandOptions {
    std::string file, out, view = "default", preferencesFile;
    int width = 1920, height = 1080;
    std::vector<std::string> sets, prefs;
    bool equilibrate = false, noLegend = false;
};

std::function<int()> setup(CLI::App& app) {
    auto o = std::make_shared<RenderCommandOptions>();
    auto* cmd = app.add_subcommand("render", "Render the model off-screen (OSMesa) to a PNG");
    cmd->add_option("FILE", o->file, "body file (.nmcb or .nmco)")->required();
    cmd->add_option("-o,--output", o->out, "PNG file to write")->required();
    cmd->add_option("--width", o->width, "image width in pixels")->capture_default_str()
        ->check(CLI::Range(1, render::OffscreenRenderer::kMaxImageSize));
    cmd->add_option("--height", o->height, "image height in pixels")->capture_default_str()
        ->check(CLI::Range(1, render::OffscreenRenderer::kMaxImageSize));
    cmd->add_option("--set", o->sets, "DOF=VALUE: set a DOF position first (radians, or 20deg)");
    cmd->add_flag("--equilibrate", o->equilibrate,
                  "equilibrate first, so muscle colours show the equilibrium forces");
    cmd->add_option("--view", o->view, "camera: default, front, side or top")->capture_default_str()
        ->check(CLI::IsMember({"default", "front", "side", "top"}, CLI::ignore_case));
    cmd->add_option("--pref", o->prefs,
                    "NAME=VALUE: override a rendering preference (e.g. MuscleColor=1,0,0, "
                    "SaturatedForceColor=0,1,1, HighForceSaturation=40, MusclePathVisible=false)");
    cmd->add_option("--preferences", o->preferencesFile,
                    "preferences file (default: the one the GUI uses, " +
                        render::defaultPreferencesPath() + ")");
    cmd->add_flag("--no-legend", o->noLegend, "no colour legend");
    return [o]() {
        // Preferences: the shared file first, then --pref overrides.
        std::string error;
        const std::string prefsPath =
            o->preferencesFile.empty() ? render::defaultPreferencesPath() : o->preferencesFile;
        render::RenderPreferences prefs = render::loadPreferences(prefsPath, &error);
        if (!error.empty()) std::cerr << "warning: " << prefsPath << ": " << error << "\n";
        for (const auto& p : o->prefs) {
            const auto eq = p.find('=');
            if (eq == std::string::npos ||
                !render::setPreference(prefs, p.substr(0, eq), p.substr(eq + 1), &error)) {
                std::cerr << "error: --pref " << p << ": "
                          << (eq == std::string::npos ? "expected NAME=VALUE" : error) << "\n";
                return 2;
            }
        }
        if (o->noLegend) prefs.showLegend = false;

        auto loaded = loadForCommand(o->file, o->sets, std::cerr);
        if (!loaded) return 1;
        const std::unique_ptr<dynamics::Simulation> simulation =
            simulationForCommand(*loaded->compiled.model, std::cerr);
        if (!simulation) return 1;
        dynamics::Simulation& sim = *simulation;
        if (o->equilibrate) {
            const analysis::EquilibrationResult eq = analysis::equilibrate(sim);
            if (!eq.solved()) {
                std::cerr << "error: equilibration " << analysis::toString(eq.status) << ": "
                          << eq.message << "\n";
                return 1;
            }
        }
        const render::Scene scene = render::buildScene(sim.snapshot(), prefs);
        const double aspect = static_cast<double>(o->width) / o->height;
        const render::Camera camera = render::namedView(scene, o->view, aspect);
        render::OffscreenRenderer renderer;
        if (!renderer.valid()) {
            std::cerr << "error: no off-screen OpenGL context: " << renderer.error() << "\n";
            return 1;
        }
        render::RenderOptions options;
        options.drawLegend = prefs.showLegend;
        const render::Image image = renderer.render(scene, camera, o->width, o->height, options);
        if (image.empty()) {
            std::cerr << "error: rendering failed: " << renderer.error() << "\n";
            return 1;
        }
        if (!render::writePng(image, o->out, &error)) {
            std::cerr << "error: " << error << "\n";
            return 1;
        }
        std::cout << "wrote " << o->out << " (" << o->width << "x" << o->height << ")\n";
        return 0;
    };
}

SINEW_COMMAND(60, setup);

}  // namespace
}  // namespace sinew::cli
