// sinew render FILE -o OUT.png: a picture of the model at its posture, from the same
// off-screen renderer the GUI's viewport and screenshots use. With --mode K, mode K of the
// stability table as translucent ghost poses around the solid equilibrium pose.
#include <iostream>

#include "Command.h"
#include "Common.h"
#include "sinew/analysis/Equilibrator.h"
#include "sinew/analysis/ModeShape.h"
#include "sinew/analysis/Stability.h"
#include "sinew/model/DofSetting.h"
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
    int mode = 0;  // 1-based; 0 = no mode
    std::string amplitude = "15deg";
    int ghosts = 4;
    double time = 0;  // s: where the perturbations are (their arrows, a moving platform)
};

// Mode `o.mode` of the stability table at the current state: its ghost poses added to
// scene, the caption set. False with a message on err.
bool addModeGhosts(dynamics::Simulation& sim, const RenderCommandOptions& o,
                   const render::RenderPreferences& prefs, render::Scene& scene,
                   std::string& caption, std::ostream& err) {
    model::DofSetting amplitude;
    std::string error;
    if (!model::parseDofSetting("amplitude=" + o.amplitude, amplitude, &error) ||
        !(amplitude.value > 0)) {
        err << "error: --amplitude " << o.amplitude
            << ": expected a positive number (radians or metres, or degrees as 15deg)\n";
        return false;
    }
    analysis::StabilityOptions options;
    options.modeShapes = true;
    const analysis::StabilityReport report = analysis::analyzeStability(sim, options);
    for (const auto& w : report.warnings) err << "warning: " << w << "\n";
    analysis::ModeMotion motion;
    if (!analysis::modeMotion(report, o.mode - 1, amplitude.value, motion, &error)) {
        err << "error: --mode " << o.mode << ": " << error << "\n";
        return false;
    }
    const std::vector<int> dofs = sim.unlockedDofs();
    std::vector<double> q0;
    for (int d : dofs) q0.push_back(sim.position(d));
    render::RenderPreferences ghostPrefs = prefs;
    ghostPrefs.showGrid = false;
    for (const Eigen::VectorXd& dq : motion.poses(o.ghosts)) {
        for (size_t k = 0; k < dofs.size(); ++k) sim.setPosition(dofs[k], q0[k] + dq[k]);
        render::addGhost(scene, render::buildScene(sim.snapshot(), ghostPrefs), 0.35,
                         {0.30, 0.50, 0.85});
    }
    for (size_t k = 0; k < dofs.size(); ++k) sim.setPosition(dofs[k], q0[k]);
    caption = analysis::describeMode(report, o.mode - 1);
    std::cout << caption << "\n";
    return true;
}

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
    cmd->add_option("--time", o->time,
                    "simulated time T (s) of the picture: the perturbations acting then are "
                    "drawn as arrows, a moving platform where its motion puts it")
        ->capture_default_str()
        ->check(CLI::Range(0.0, 1e9));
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
    cmd->add_flag("--no-legend", o->noLegend, "no colour legend and no mode caption");
    cmd->add_option("--mode", o->mode,
                    "K: draw mode K of the stability table (1 = the first row) as translucent "
                    "ghost poses around the solid pose; use with --equilibrate")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--amplitude", o->amplitude,
                    "the ghosts' largest DOF excursion: radians (metres for a translation), "
                    "or degrees as 15deg")
        ->capture_default_str();
    cmd->add_option("--ghosts", o->ghosts,
                    "ghost poses: phases over a period (oscillatory mode), or half on each "
                    "side of the pose (real mode)")
        ->capture_default_str()
        ->check(CLI::Range(2, 12));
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
        sim.setTime(o->time);
        if (o->equilibrate) {
            const analysis::EquilibrationResult eq = analysis::equilibrate(sim);
            if (!eq.solved()) {
                std::cerr << "error: equilibration " << analysis::toString(eq.status) << ": "
                          << eq.message << "\n";
                return 1;
            }
        }
        render::Scene scene = render::buildScene(sim.snapshot(), prefs);
        std::string caption;
        if (o->mode > 0 && !addModeGhosts(sim, *o, prefs, scene, caption, std::cerr)) return 1;
        const double aspect = static_cast<double>(o->width) / o->height;
        const render::Camera camera = render::namedView(scene, o->view, aspect);
        render::OffscreenRenderer renderer;
        if (!renderer.valid()) {
            std::cerr << "error: no off-screen OpenGL context: " << renderer.error() << "\n";
            return 1;
        }
        render::RenderOptions options;
        options.drawLegend = prefs.showLegend;
        options.caption = o->noLegend ? std::string() : caption;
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
