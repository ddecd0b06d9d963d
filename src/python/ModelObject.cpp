#include "ModelObject.h"

#include <cmath>
#include <sstream>
#include <utility>

#include "sinew/Assert.h"
#include "sinew/dynamics/MakeSimulation.h"
#include "sinew/model/ClosestName.h"
#include "sinew/model/Compiler.h"
#include "sinew/model/DocumentEdits.h"
#include "sinew/model/Vocabulary.h"
#include "sinew/render/OffscreenRenderer.h"

namespace sinew::python {

namespace {

std::string withoutFinalNewline(std::string text) {
    if (!text.empty() && text.back() == '\n') text.pop_back();
    return text;
}

// "no degree of freedom named 'x' (closest: 'link1rz'; the model has: a, b, c)".
std::string unknown(const char* what, const std::string& name,
                    const std::vector<std::string>& names) {
    std::string out = std::string("no ") + what + " named '" + name + "'";
    const std::string hint = model::closestName(name, names);
    if (!hint.empty()) out += " (did you mean '" + hint + "'?)";
    out += names.empty() ? "; the model has none" : "; the model has ";
    for (size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + names[i];
    return out;
}

// A value the body file could not hold is refused here, not at the next load of a save:
// the range of <parent><tag> in the vocabulary (finite, e.g. a State within 1e6).
void requireInRange(const std::string& what, double value, std::string_view parent,
                    std::string_view tag) {
    const model::ElementSpec* spec = model::findElement(parent, tag);
    if (std::isfinite(value) && (!spec || spec->range.contains(value))) return;
    std::ostringstream out;
    out << what << " must be a finite number";
    if (spec) out << " " << spec->range.describe() << (spec->unit.empty() ? "" : " ") << spec->unit;
    out << ", got " << value;
    throw std::invalid_argument(out.str());
}

}  // namespace

// Every diagnostic, warnings too: a warning is often what explains the error after it.
ModelError::ModelError(const model::Diagnostics& d)
    : std::runtime_error(withoutFinalNewline(d.format())), diagnostics_(d.items()) {}

ModelError::ModelError(const std::string& file, const std::string& message)
    : std::runtime_error(file + ": error: " + message),
      diagnostics_{{model::Severity::Error, file, 0, message}} {}

ModelObject::ModelObject(std::unique_ptr<io::Document> document, model::Model compiled,
                         model::Diagnostics diagnostics)
    : document_(std::move(document)),
      loaded_(std::move(compiled)),
      diagnostics_(std::move(diagnostics)) {
    // makeSimulation never throws: a model Simbody refuses comes back as diagnostics.
    sim_ = dynamics::makeSimulation(loaded_, diagnostics_);
    if (!sim_) throw ModelError(diagnostics_);
}

ModelObject::~ModelObject() = default;

std::unique_ptr<ModelObject> ModelObject::load(const std::string& path) {
    model::LoadedModel loaded = model::loadModel(path);
    return fromCompiled(std::move(loaded.document), std::move(loaded.compiled));
}

std::unique_ptr<ModelObject> ModelObject::loads(const std::string& xml, const std::string& path) {
    auto document = std::make_unique<io::Document>();
    io::LoadError error;
    if (!document->loadString(xml, path, &error)) {
        model::Diagnostics d;
        d.error(path, error.line, error.message);
        throw ModelError(d);
    }
    model::CompileResult compiled = model::compile(*document);
    return fromCompiled(std::move(document), std::move(compiled));
}

std::unique_ptr<ModelObject> ModelObject::fromCompiled(std::unique_ptr<io::Document> document,
                                                       model::CompileResult compiled) {
    if (!compiled.ok()) throw ModelError(compiled.diagnostics);
    return std::unique_ptr<ModelObject>(
        new ModelObject(std::move(document), std::move(*compiled.model), compiled.diagnostics));
}

int ModelObject::dof(const std::string& name) const {
    const int d = sim_->findDof(name);
    if (d < 0) throw UnknownName(unknown("degree of freedom", name, dofNames()));
    return d;
}

int ModelObject::muscle(const std::string& name) const {
    const int m = loaded_.findMuscle(name);
    if (m < 0) throw UnknownName(unknown("muscle", name, muscleNames()));
    return m;
}

int ModelObject::neuron(const std::string& name) const {
    const int n = loaded_.findNeuron(name);
    if (n >= 0) return n;
    const int m = loaded_.findMuscle(name);
    if (m >= 0 && loaded_.muscles[m].neuron >= 0)
        throw UnknownName("'" + name + "' is a muscle; its motor neuron is '" +
                          loaded_.neurons[loaded_.muscles[m].neuron].name + "'");
    throw UnknownName(unknown("neuron", name, neuronNames()));
}

std::vector<std::string> ModelObject::dofNames() const {
    std::vector<std::string> out;
    for (int d = 0; d < sim_->dofCount(); ++d) out.push_back(sim_->dofName(d));
    return out;
}

std::vector<std::string> ModelObject::muscleNames() const {
    std::vector<std::string> out;
    for (const auto& m : loaded_.muscles) out.push_back(m.name);
    return out;
}

std::vector<std::string> ModelObject::neuronNames() const {
    std::vector<std::string> out;
    for (const auto& n : loaded_.neurons) out.push_back(n.name);
    return out;
}

void ModelObject::setPosition(int dof, double value) {
    requireInRange("the position of '" + sim_->dofName(dof) + "'", value, "DegreeOfFreedom",
                   "State");
    sim_->setPosition(dof, value);
}

void ModelObject::setVelocity(int dof, double value) {
    requireInRange("the velocity of '" + sim_->dofName(dof) + "'", value, "DegreeOfFreedom",
                   "State");
    if (sim_->isLocked(dof) && value != 0)
        throw std::invalid_argument("'" + sim_->dofName(dof) +
                                    "' is locked: its velocity is 0 (unlock it first)");
    sim_->setVelocity(dof, value);
}

void ModelObject::setSynapse(int neuron, double value) {
    requireInRange("the synapse of '" + loaded_.neurons[neuron].name + "'", value, "Neuron",
                   "Synapse");
    sim_->setNeuronSynapse(neuron, value);
}

void ModelObject::setLocked(const std::vector<int>& dofs, bool locked) {
    std::vector<int> changed;
    for (int d : dofs)
        if (sim_->isLocked(d) != locked) {
            sim_->setLocked(d, locked);
            changed.push_back(d);
        }
    model::Diagnostics why;
    if (locked || changed.empty() || dynamics::checkMassMatrix(*sim_, why)) return;
    for (int d : changed) sim_->setLocked(d, true);
    std::string names;
    for (int d : changed) names += (names.empty() ? "'" : ", '") + sim_->dofName(d) + "'";
    throw std::invalid_argument("cannot unlock " + names + ": " +
                                withoutFinalNewline(why.format()) + " (the DOFs stay locked)");
}

void ModelObject::writeState(io::Document& doc) const {
    const auto order = loaded_.dofOrder();
    for (int d = 0; d < sim_->dofCount(); ++d) {
        const model::DegreeOfFreedom& was = loaded_.dof(order[d]);
        const double q = sim_->position(d), u = sim_->velocity(d);
        // The names are the loaded document's own, so the edits find their elements.
        if (q != was.position || u != was.velocity)
            SINEW_ASSERT(model::setDofState(doc, was.name, q, u), "the DOF is in its document");
        if (sim_->isLocked(d) != was.locked)
            SINEW_ASSERT(model::setDofLocked(doc, was.name, sim_->isLocked(d)),
                         "the DOF is in its document");
    }
    for (size_t n = 0; n < loaded_.neurons.size(); ++n) {
        const double s = sim_->neuronSynapse(static_cast<int>(n));
        if (s != loaded_.neurons[n].synapse)
            SINEW_ASSERT(model::setNeuronSynapse(doc, loaded_.neurons[n].name, s),
                         "the neuron is in its document");
    }
}

std::string ModelObject::documentText() const {
    io::Document doc;
    doc.copyFrom(*document_);
    writeState(doc);
    return doc.toString();
}

void ModelObject::save(const std::string& path) const {
    io::Document doc;
    doc.copyFrom(*document_);
    doc.setPath(document_->path());
    writeState(doc);
    std::string error;
    if (!doc.saveFile(path, &error)) throw FileError(error);
}

std::unique_ptr<ModelObject> ModelObject::copy() const {
    auto out = loads(documentText(), path());
    out->sim_->setTime(sim_->time());
    out->sim_->saveInitialState();
    return out;
}

render::OffscreenRenderer& ModelObject::renderer() {
    if (!renderer_) {
        auto r = std::make_unique<render::OffscreenRenderer>();
        if (!r->valid())
            throw std::runtime_error("no off-screen OpenGL context (OSMesa): " + r->error());
        renderer_ = std::move(r);
    }
    return *renderer_;
}

ModelObject::Use::Use(ModelObject& m) : model_(m) {
    if (model_.busy_.exchange(true))
        throw std::runtime_error(
            "this sinew.Model is in use by another thread; give each thread its own model "
            "(model.copy())");
}

ModelObject::Use::~Use() { model_.busy_ = false; }

}  // namespace sinew::python
