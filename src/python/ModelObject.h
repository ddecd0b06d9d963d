#pragma once
// The object behind sinew.Model: one body file's Document, the Model compiled from it and
// the Simulation built from that, with every DOF, muscle and neuron found by name. Plain
// C++ (no Python types), so the long calls can run with the GIL released.
#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sinew/dynamics/Simulation.h"
#include "sinew/io/Document.h"
#include "sinew/model/Compiler.h"
#include "sinew/model/Diagnostic.h"
#include "sinew/model/Model.h"

namespace sinew::render {
class OffscreenRenderer;
}

namespace sinew::python {

// A body file that cannot be used (sinew.ModelError): every diagnostic, errors and warnings.
class ModelError : public std::runtime_error {
public:
    explicit ModelError(const model::Diagnostics& d);
    ModelError(const std::string& file, const std::string& message);
    const std::vector<model::Diagnostic>& diagnostics() const { return diagnostics_; }

private:
    std::vector<model::Diagnostic> diagnostics_;
};

// A DOF, muscle or neuron name the model does not have (KeyError), with the closest one.
class UnknownName : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A file that cannot be written (OSError).
class FileError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Degrees to radians exactly as `--set DOF=20deg` converts them (model/DofSetting.cpp).
inline constexpr double kRadiansPerDegree = 3.14159265358979323846 / 180;

class ModelObject {
public:
    // Throw ModelError with every diagnostic when the file does not compile.
    static std::unique_ptr<ModelObject> load(const std::string& path);
    static std::unique_ptr<ModelObject> loads(const std::string& xml, const std::string& path);
    ~ModelObject();

    const std::string& path() const { return document_->path(); }
    // The warnings of the load (a model with errors never gets this far).
    const model::Diagnostics& diagnostics() const { return diagnostics_; }
    dynamics::Simulation& sim() { return *sim_; }
    const dynamics::Simulation& sim() const { return *sim_; }

    // Index by name (case-insensitive); UnknownName with the closest name when absent.
    int dof(const std::string& name) const;
    int muscle(const std::string& name) const;
    int neuron(const std::string& name) const;
    std::vector<std::string> dofNames() const;
    std::vector<std::string> muscleNames() const;
    std::vector<std::string> neuronNames() const;

    // Values the body file can hold only (std::invalid_argument otherwise): finite, in the
    // vocabulary's range, so no NaN reaches Simbody and a save always loads again.
    void setPosition(int dof, double value);
    void setVelocity(int dof, double value);
    void setSynapse(int neuron, double value);
    // Locks or unlocks DOFs; an unlock that would leave the mass matrix singular (a DOF
    // that moves no inertia) is undone and refused with std::invalid_argument, as
    // dynamics::makeSimulation refuses such a file.
    void setLocked(const std::vector<int>& dofs, bool locked);

    // The body file as save() writes it: the loaded Document, unchanged but for what
    // differs from the file now: DOF states and locks, constant synapses.
    std::string documentText() const;
    // Atomic (io::Document::saveFile); FileError with the reason on failure.
    void save(const std::string& path) const;
    // An independent model of the same file in the same state (documentText(), reloaded).
    std::unique_ptr<ModelObject> copy() const;

    // One renderer per model, made on first use; std::runtime_error when OSMesa fails.
    render::OffscreenRenderer& renderer();

    // Marks the model busy for the lifetime of a call; a second call from another thread
    // meanwhile gets std::runtime_error instead of racing on the same Simbody state.
    class Use {
    public:
        explicit Use(ModelObject& m);
        ~Use();
        Use(const Use&) = delete;
        Use& operator=(const Use&) = delete;

    private:
        ModelObject& model_;
    };

private:
    ModelObject(std::unique_ptr<io::Document> document, model::Model compiled,
                model::Diagnostics diagnostics);
    static std::unique_ptr<ModelObject> fromCompiled(std::unique_ptr<io::Document> document,
                                                     model::CompileResult compiled);
    void writeState(io::Document& doc) const;

    std::unique_ptr<io::Document> document_;
    model::Model loaded_;  // compiled from document_: what documentText() compares against
    model::Diagnostics diagnostics_;
    std::unique_ptr<dynamics::Simulation> sim_;
    std::unique_ptr<render::OffscreenRenderer> renderer_;
    std::atomic<bool> busy_{false};
};

}  // namespace sinew::python
