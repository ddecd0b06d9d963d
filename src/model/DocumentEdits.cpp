#include "sinew/model/DocumentEdits.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <charconv>
#include <cstdlib>
#include <functional>
#include <sstream>

#include "sinew/Assert.h"

namespace sinew::model {

using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

namespace {

XMLElement* findNamed(XMLElement* section, const char* tag, const std::string& name) {
    for (auto* e : io::children(section, tag))
        if (io::equalsIgnoreCase(io::nameOf(e), name)) return e;
    return nullptr;
}

XMLElement* findDof(io::Document& doc, const std::string& dof) {
    for (auto* bodies : io::children(doc.root(), "Bodies"))
        for (auto* body : io::children(bodies, "RigidBody"))
            if (auto* d = findNamed(body, "DegreeOfFreedom", dof)) return d;
    return nullptr;
}

XMLElement* findNeuron(io::Document& doc, const std::string& neuron) {
    for (auto* neurons : io::children(doc.root(), "Neurons"))
        if (auto* n = findNamed(neurons, "Neuron", neuron)) return n;
    return nullptr;
}

// The child with this tag (any case), created at the end when missing.
XMLElement* child(XMLElement* parent, const char* tag) {
    if (auto* c = io::firstChild(parent, tag)) return c;
    return parent->InsertNewChildElement(tag);
}

}  // namespace

namespace {

// Every element below e (e included), depth first.
void forEachElement(XMLElement* e, const std::function<void(XMLElement*)>& f) {
    f(e);
    for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) forEachElement(c, f);
}

bool isTag(const XMLElement* e, const char* tag) { return io::equalsIgnoreCase(e->Name(), tag); }

// A reference written as text (<MotorNeuron> old </MotorNeuron>): the name replaced when it
// is old (ignoring case), the whitespace around it kept.
void renameTextReference(XMLElement* ref, const std::string& old, const std::string& to) {
    const std::string text = io::textOf(ref);
    const auto a = text.find_first_not_of(" \t\r\n");
    if (a == std::string::npos) return;
    const auto b = text.find_last_not_of(" \t\r\n");
    if (io::equalsIgnoreCase(text.substr(a, b - a + 1), old))
        io::setText(ref, text.substr(0, a) + to + text.substr(b + 1));
}

}  // namespace

bool renameElement(io::Document& doc, XMLElement* e, const std::string& newName,
                   std::string* error) {
    auto fail = [&](const std::string& m) {
        if (error) *error = m;
        return false;
    };
    if (!e || !io::attribute(e, "Name")) return fail("this element has no Name");
    const std::string old = io::nameOf(e);
    if (newName.empty()) return fail("a name cannot be empty");
    for (char c : newName)
        if (std::isspace(static_cast<unsigned char>(c)))
            return fail("'" + newName + "': a name cannot hold spaces");
    if (newName == old) return true;
    if (isTag(e, "RigidBody") && io::equalsIgnoreCase(newName, "ground"))
        return fail("'ground' is the reserved name of the world frame");
    if (auto* parent = e->Parent())
        for (auto* sibling = parent->FirstChildElement(); sibling; sibling = sibling->NextSiblingElement())
            if (sibling != e && io::equalsIgnoreCase(sibling->Name(), e->Name()) &&
                io::equalsIgnoreCase(io::nameOf(sibling), newName))
                return fail(std::string("there is already a ") + e->Name() + " named '" +
                            io::nameOf(sibling) + "'");

    if (doc.root()) {
        if (isTag(e, "RigidBody")) {
            forEachElement(doc.root(), [&](XMLElement* x) {
                const char* parent = io::attribute(x, "Parent");
                if (parent && io::equalsIgnoreCase(parent, old))
                    io::setAttribute(x, "Parent", newName.c_str());
            });
        } else if (isTag(e, "Neuron")) {
            for (auto* muscles : io::children(doc.root(), "Muscles"))
                for (auto* muscle : io::children(muscles, "Muscle"))
                    for (auto* ref : io::children(muscle, "MotorNeuron")) {
                        if (io::equalsIgnoreCase(io::nameOf(ref), old))
                            io::setAttribute(ref, "Name", newName.c_str());
                        renameTextReference(ref, old, newName);
                    }
        } else if (isTag(e, "DegreeOfFreedom") || isTag(e, "Muscle") || isTag(e, "Perturbation")) {
            // The columns of recorded samples (<Dynamic>) are named after DOFs, muscles and
            // perturbations.
            const bool dof = isTag(e, "DegreeOfFreedom");
            const std::vector<std::pair<std::string, std::string>> renames =
                dof ? std::vector<std::pair<std::string, std::string>>{{old, newName},
                                                                       {old + "_velocity",
                                                                        newName + "_velocity"}}
                : isTag(e, "Perturbation")
                    ? std::vector<std::pair<std::string, std::string>>{{old + "_value",
                                                                        newName + "_value"}}
                    : std::vector<std::pair<std::string, std::string>>{
                          {old + "_force", newName + "_force"},
                          {old + "_activation", newName + "_activation"}};
            // A Motion perturbation names the DOF it moves.
            if (dof)
                for (auto* env : io::children(doc.root(), "Environment"))
                    for (auto* list : io::children(env, "Perturbations"))
                        for (auto* p : io::children(list, "Perturbation"))
                            for (auto* ref : io::children(p, "DegreeOfFreedom"))
                                renameTextReference(ref, old, newName);
            for (auto* dynamic : io::children(doc.root(), "Dynamic"))
                for (auto* columns : io::children(dynamic, "Columns")) {
                    std::istringstream in(io::textOf(columns));
                    std::string out, word;
                    while (in >> word) {
                        for (const auto& [from, to] : renames)
                            if (io::equalsIgnoreCase(word, from)) word = to;
                        out += (out.empty() ? "" : " ") + word;
                    }
                    io::setText(columns, out);
                }
        } else if (isTag(e, "Spline")) {
            for (auto* muscles : io::children(doc.root(), "Muscles"))
                for (auto* muscle : io::children(muscles, "Muscle"))
                    for (auto* model : io::children(muscle, "Model"))  // <Model Type="Zajac">
                        for (auto* refs : io::children(model, "FunctionReferences"))
                            for (auto* ref = refs->FirstChildElement(); ref; ref = ref->NextSiblingElement())
                                renameTextReference(ref, old, newName);
            // A perturbation's shape may be a spline (its Type, or the original's Parent).
            for (auto* env : io::children(doc.root(), "Environment"))
                for (auto* list : io::children(env, "Perturbations"))
                    for (auto* p : io::children(list, "Perturbation"))
                        for (auto* sp : io::children(p, "ShapeParameters"))
                            for (const char* attr : {"Type", "Parent"})
                                if (const char* v = io::attribute(sp, attr);
                                    v && io::equalsIgnoreCase(v, old))
                                    io::setAttribute(sp, attr, newName.c_str());
        }
    }
    io::setAttribute(e, "Name", newName.c_str());
    return true;
}

bool setAttributesFromText(XMLElement* e, const std::string& text, std::string* error) {
    auto fail = [&](const std::string& m) {
        if (error) *error = m;
        return false;
    };
    // name="value" pairs separated by whitespace.
    std::vector<std::pair<std::string, std::string>> pairs;
    size_t i = 0;
    auto skipSpace = [&] {
        while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    };
    for (skipSpace(); i < text.size(); skipSpace()) {
        const size_t start = i;
        // An XML name: a letter, '_' or ':' first, then also digits, '-' and '.'.
        auto nameChar = [&](size_t k, bool first) {
            const unsigned char c = static_cast<unsigned char>(text[k]);
            return std::isalpha(c) || c == '_' || c == ':' || c >= 0x80 ||
                   (!first && (std::isdigit(c) || c == '-' || c == '.'));
        };
        while (i < text.size() && nameChar(i, i == start)) ++i;
        const std::string name = text.substr(start, i - start);
        skipSpace();
        if (name.empty() || i >= text.size() || text[i] != '=')
            return fail("expected name=\"value\" at '" + text.substr(start) + "'");
        ++i;
        skipSpace();
        if (i >= text.size() || (text[i] != '"' && text[i] != '\''))
            return fail("the value of " + name + " must be in quotes");
        const char quote = text[i++];
        const size_t end = text.find(quote, i);
        if (end == std::string::npos) return fail("the value of " + name + " has no closing quote");
        if (io::equalsIgnoreCase(name, "Name"))
            return fail("the Name is edited in the Element column, not here");
        for (const auto& p : pairs)
            if (io::equalsIgnoreCase(p.first, name)) return fail(name + " is given twice");
        // The five XML entities, so any value can be written (&quot; inside "...").
        std::string value = text.substr(i, end - i), decoded;
        for (size_t k = 0; k < value.size(); ++k) {
            static const std::pair<const char*, char> entities[] = {
                {"&quot;", '"'}, {"&apos;", '\''}, {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}};
            bool hit = false;
            for (const auto& [entity, c] : entities)
                if (value.compare(k, std::strlen(entity), entity) == 0) {
                    decoded += c;
                    k += std::strlen(entity) - 1;
                    hit = true;
                    break;
                }
            if (!hit) decoded += value[k];
        }
        pairs.emplace_back(name, decoded);
        i = end + 1;
    }
    // Remove what is not listed (keeping Name), then set the rest in the order given.
    std::vector<std::string> drop;
    for (const auto* a = e->FirstAttribute(); a; a = a->Next()) {
        if (io::equalsIgnoreCase(a->Name(), "Name")) continue;
        bool kept = false;
        for (const auto& p : pairs) kept = kept || io::equalsIgnoreCase(p.first, a->Name());
        if (!kept) drop.emplace_back(a->Name());
    }
    for (const auto& d : drop) e->DeleteAttribute(d.c_str());
    for (const auto& [name, value] : pairs) io::setAttribute(e, name.c_str(), value.c_str());
    return true;
}

std::string formatNumber(double v) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

bool setDofState(io::Document& doc, const std::string& dof, double position, double velocity) {
    XMLElement* d = doc.root() ? findDof(doc, dof) : nullptr;
    if (!d) return false;
    XMLElement* state = io::firstChild(d, "State");
    if (!state) {
        state = d->InsertNewChildElement("State");
        state->SetAttribute("Type", "Kinematic");
    }
    io::setText(state, formatNumber(position) + " " + formatNumber(velocity));
    return true;
}

bool setDofLocked(io::Document& doc, const std::string& dof, bool locked) {
    XMLElement* d = doc.root() ? findDof(doc, dof) : nullptr;
    if (!d) return false;
    io::setText(child(d, "Locked"), locked ? "true" : "false");
    return true;
}

bool setNeuronSynapse(io::Document& doc, const std::string& neuron, double value) {
    XMLElement* n = doc.root() ? findNeuron(doc, neuron) : nullptr;
    if (!n) return false;
    XMLElement* synapse = nullptr;
    for (auto* s : io::children(n, "Synapse")) {
        const char* type = io::attribute(s, "Type");
        if (type && io::equalsIgnoreCase(type, "constant")) {
            synapse = s;
            break;
        }
    }
    if (!synapse) {
        synapse = n->InsertNewChildElement("Synapse");
        synapse->SetAttribute("Name", "synapse1");
        synapse->SetAttribute("Type", "constant");
        io::setText(synapse, formatNumber(value) + " 0");
        return true;
    }
    // Replace the first number, keep whatever follows it.
    std::istringstream in(io::textOf(synapse));
    std::string first, rest, token;
    in >> first;
    while (in >> token) rest += " " + token;
    io::setText(synapse, formatNumber(value) + rest);
    return true;
}

bool setNeuronEqBounds(io::Document& doc, const std::string& neuron, double lower, double upper) {
    XMLElement* n = doc.root() ? findNeuron(doc, neuron) : nullptr;
    if (!n) return false;
    io::setText(child(n, "EqBounds"), formatNumber(lower) + " " + formatNumber(upper));
    return true;
}

bool setNeuronEqQCost(io::Document& doc, const std::string& neuron, double value) {
    XMLElement* n = doc.root() ? findNeuron(doc, neuron) : nullptr;
    if (!n) return false;
    io::setText(child(n, "EqQCost"), formatNumber(value));
    return true;
}

bool setNeuronEqCCost(io::Document& doc, const std::string& neuron, double value) {
    XMLElement* n = doc.root() ? findNeuron(doc, neuron) : nullptr;
    if (!n) return false;
    io::setText(child(n, "EqCCost"), formatNumber(value));
    return true;
}

bool setEquilibrationType(io::Document& doc, const std::string& type) {
    return setParameter(doc, "EquilibrationType", type);
}

bool setParameter(io::Document& doc, const char* tag, const std::string& text) {
    XMLElement* root = doc.root();
    if (!root) return false;
    io::setText(child(child(root, "Parameters"), tag), text);
    return true;
}

bool storePosture(io::Document& doc, const std::string& name, const std::vector<DofValue>& values) {
    bool any = false;
    for (const auto& v : values) {
        XMLElement* d = doc.root() ? findDof(doc, v.dof) : nullptr;
        if (!d) continue;
        XMLElement* posture = findNamed(d, "Posture", name);
        if (!posture) {
            posture = d->InsertNewChildElement("Posture");
            posture->SetAttribute("Name", name.c_str());
        }
        io::setText(posture, formatNumber(v.position) + " " + formatNumber(v.velocity));
        any = true;
    }
    return any;
}

bool setSimulationDuration(io::Document& doc, double seconds) {
    return setParameter(doc, "SimulationDuration", formatNumber(seconds));
}

bool setIntegrator(io::Document& doc, const std::string& name) {
    return setParameter(doc, "Integrator", name);
}

bool setNeuronsEquilibration(io::Document& doc, const std::vector<NeuronEqTarget>& neurons,
                             NeuronEqSetting setting, double value) {
    for (const auto& n : neurons)
        if (!doc.root() || !findNeuron(doc, n.neuron)) return false;
    bool all = true;  // (each exists: checked above)
    for (const auto& n : neurons) switch (setting) {
            case NeuronEqSetting::CCost: all = setNeuronEqCCost(doc, n.neuron, value) && all; break;
            case NeuronEqSetting::LowerBound:
                all = setNeuronEqBounds(doc, n.neuron, value, n.upper) && all;
                break;
            case NeuronEqSetting::UpperBound:
                all = setNeuronEqBounds(doc, n.neuron, n.lower, value) && all;
                break;
            case NeuronEqSetting::QCost: all = setNeuronEqQCost(doc, n.neuron, value) && all; break;
        }
    return all;
}

bool setDofStates(io::Document& doc, const std::vector<DofValue>& values) {
    for (const auto& v : values)
        if (!doc.root() || !findDof(doc, v.dof)) return false;
    bool all = true;  // (each exists: checked above)
    for (const auto& v : values) all = setDofState(doc, v.dof, v.position, v.velocity) && all;
    return all;
}

// ---------------------------------------------------------------------------------------
// Building a model

namespace {

// The seed tutorial's force curves (its <Functions>, copied verbatim), for a new muscle in a
// file that has none.
struct TutorialCurve {
    const char* name;
    const char* points;  // x y pairs, one a line
};
const TutorialCurve kTutorialCurves[] = {
    {"activeforcelengthcurve",
     "-5. 0.\n0. 0.\n4.01E-1 0.\n4.02E-1 0.\n4.035E-1 0.\n"
     "5.2725E-1 2.2667E-1\n6.2875E-1 6.3667E-1\n7.1875E-1 8.5667E-1\n"
     "8.6125E-1 9.5E-1\n1.045 9.9333E-1\n1.2175 7.7E-1\n1.4387 2.4667E-1\n"
     "1.6187 0.\n1.62 0.\n1.621 0.\n2.2 0.\n5. 0.\n"},
    {"passiveforcelengthcurve",
     "-5. 0.\n9.98E-1 0.\n9.99E-1 0.\n1. 0.\n1.1 3.5E-2\n1.2 1.2E-1\n"
     "1.3 2.6E-1\n1.4 5.5E-1\n1.5 1.17\n1.6 2.\n1.601 2.\n1.602 2.\n5. 2.\n"},
    {"velocityforcecurve",
     "-1. 0.\n-9.5E-1 1.0417E-2\n-9.E-1 2.1739E-2\n-8.5E-1 3.4091E-2\n"
     "-8.E-1 4.7619E-2\n-7.5E-1 6.25E-2\n-7.E-1 7.8947E-2\n"
     "-6.5E-1 9.7222E-2\n-6.E-1 1.1765E-1\n-5.5E-1 1.4062E-1\n"
     "-5.E-1 1.6667E-1\n-4.5E-1 1.9643E-1\n-4.E-1 2.3077E-1\n"
     "-3.5E-1 2.7083E-1\n-3.E-1 3.1818E-1\n-2.5E-1 3.75E-1\n"
     "-2.E-1 4.4444E-1\n-1.5E-1 5.3125E-1\n-1.E-1 6.4286E-1\n"
     "-5.E-2 7.9167E-1\n0. 1.\n5.E-2 1.482\n1.E-1 1.6016\n1.5E-1 1.6558\n"
     "2.E-1 1.6867\n2.5E-1 1.7068\n3.E-1 1.7208\n3.5E-1 1.7311\n"
     "4.E-1 1.7391\n4.5E-1 1.7454\n5.E-1 1.7505\n5.5E-1 1.7547\n"
     "6.E-1 1.7583\n6.5E-1 1.7614\n7.E-1 1.764\n7.5E-1 1.7663\n8.E-1 1.7683\n"
     "8.5E-1 1.7701\n9.E-1 1.7717\n9.5E-1 1.7732\n1. 1.7745\n"},
};

// Root sections in the order the shipped files use, for a section a file lacks.
const char* const kSectionOrder[] = {"Functions",   "Parameters", "Bodies",
                                     "Environment", "Muscles",    "Neurons"};

XMLElement* section(io::Document& doc, const char* tag) {
    XMLElement* root = doc.root();
    if (!root) return nullptr;
    if (auto* s = io::firstChild(root, tag)) return s;
    // Before the first existing section that comes after it.
    bool after = false;
    XMLElement* before = nullptr;
    for (const char* t : kSectionOrder) {
        if (io::equalsIgnoreCase(t, tag)) {
            after = true;
            continue;
        }
        if (after && !before) before = io::firstChild(root, t);
    }
    XMLElement* e = doc.xml().NewElement(tag);
    if (!before) return root->InsertEndChild(e)->ToElement();
    XMLNode* previous = before->PreviousSibling();
    return (previous ? root->InsertAfterChild(previous, e) : root->InsertFirstChild(e))
        ->ToElement();
}

// Every element with this tag in the root's sections of that kind (Bodies/RigidBody, ...).
std::vector<const XMLElement*> allOf(const io::Document& doc, const char* sectionTag,
                                     const char* tag) {
    std::vector<const XMLElement*> out;
    if (!doc.root()) return out;
    for (const auto* sec : io::children(doc.root(), sectionTag))
        for (const auto* e : io::children(sec, tag)) out.push_back(e);
    return out;
}

std::vector<const XMLElement*> allDofs(const io::Document& doc) {
    std::vector<const XMLElement*> out;
    for (const auto* b : allOf(doc, "Bodies", "RigidBody"))
        for (const auto* d : io::children(b, "DegreeOfFreedom")) out.push_back(d);
    return out;
}

// The kind an element tag names, for messages and uniqueness.
std::vector<const XMLElement*> sameKind(const io::Document& doc, const char* tag) {
    if (io::equalsIgnoreCase(tag, "RigidBody")) return allOf(doc, "Bodies", "RigidBody");
    if (io::equalsIgnoreCase(tag, "DegreeOfFreedom")) return allDofs(doc);
    if (io::equalsIgnoreCase(tag, "Muscle")) return allOf(doc, "Muscles", "Muscle");
    if (io::equalsIgnoreCase(tag, "Neuron")) return allOf(doc, "Neurons", "Neuron");
    if (io::equalsIgnoreCase(tag, "Spline")) return allOf(doc, "Functions", "Spline");
    if (io::equalsIgnoreCase(tag, "Perturbation")) {
        std::vector<const XMLElement*> out;
        for (const auto* env : allOf(doc, "Environment", "Perturbations"))
            for (const auto* p : io::children(env, "Perturbation")) out.push_back(p);
        return out;
    }
    return {};
}

bool taken(const io::Document& doc, const char* tag, const std::string& name) {
    if (io::equalsIgnoreCase(tag, "RigidBody") && io::equalsIgnoreCase(name, "ground")) return true;
    for (const auto* e : sameKind(doc, tag))
        if (io::equalsIgnoreCase(io::nameOf(e), name)) return true;
    return false;
}

bool fail(std::string* error, const std::string& message) {
    if (error) *error = message;
    return false;
}

XMLElement* refuse(std::string* error, const std::string& message) {
    fail(error, message);
    return nullptr;
}

// A name a new element of `kind` (words for messages) may take.
bool checkNewName(const io::Document& doc, const char* tag, const char* kind,
                  const std::string& name, std::string* error) {
    if (!doc.root()) return fail(error, "the document has no <NeuromechanicFile> root");
    if (name.empty()) return fail(error, std::string("a ") + kind + " needs a name");
    for (char c : name)
        if (std::isspace(static_cast<unsigned char>(c)))
            return fail(error, "'" + name + "': a name cannot hold spaces");
    if (io::equalsIgnoreCase(tag, "RigidBody") && io::equalsIgnoreCase(name, "ground"))
        return fail(error, "'ground' is the reserved name of the world frame");
    if (taken(doc, tag, name))
        return fail(error, std::string("there is already a ") + kind + " named '" + name + "'");
    return true;
}

bool bodyExists(const io::Document& doc, const std::string& body) {
    return io::equalsIgnoreCase(body, "ground") || taken(doc, "RigidBody", body);
}

std::string vectorText(const double* v, int n) {
    std::string out;
    for (int i = 0; i < n; ++i) out += (i ? " " : "") + formatNumber(v[i]);
    return out;
}

XMLElement* child(XMLElement* parent, const char* tag, const std::string& text) {
    XMLElement* e = parent->InsertNewChildElement(tag);
    io::setText(e, text);
    return e;
}

XMLElement* findOfKind(io::Document& doc, const char* tag, const std::string& name) {
    for (const auto* e : sameKind(doc, tag))
        if (io::equalsIgnoreCase(io::nameOf(e), name)) return const_cast<XMLElement*>(e);
    return nullptr;
}

XMLElement* musclePath(XMLElement* muscle) {
    for (auto* model : io::children(muscle, "Model"))
        if (auto* path = io::firstChild(model, "MusclePath")) return path;
    return nullptr;
}

std::string trimmed(const std::string& s) {
    const auto a = s.find_first_not_of(" \t\r\n");
    if (a == std::string::npos) return {};
    return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

// The named element an element belongs to (itself, or its nearest named ancestor).
const XMLElement* owner(const XMLElement* e) {
    for (const XMLNode* n = e; n && n->ToElement(); n = n->Parent())
        if (!io::nameOf(n->ToElement()).empty()) return n->ToElement();
    return nullptr;
}

std::string describe(const XMLElement* e) {
    const XMLElement* o = owner(e);
    return o ? std::string(o->Name()) + " " + io::nameOf(o) : std::string(e->Name());
}

}  // namespace

std::string freeName(const io::Document& doc, const char* tag, const std::string& base) {
    if (!taken(doc, tag, base)) return base;
    for (int i = 2;; ++i)
        if (!taken(doc, tag, base + std::to_string(i))) return base + std::to_string(i);
}

std::string motorNeuronName(const std::string& muscle) {
    if (muscle.size() > 6 && io::equalsIgnoreCase(muscle.substr(0, 6), "Muscle"))
        return "Neuron" + muscle.substr(6);
    return "Neuron" + muscle;
}

XMLElement* addBody(io::Document& doc, const BodySpec& spec, std::string* error) {
    if (!checkNewName(doc, "RigidBody", "body", spec.name, error)) return nullptr;
    if (!bodyExists(doc, spec.parent))
        return refuse(error,
                      "there is no body '" + spec.parent + "' to attach '" + spec.name + "' to");
    XMLElement* b = section(doc, "Bodies")->InsertNewChildElement("RigidBody");
    b->SetAttribute("Name", spec.name.c_str());
    child(b, "FrameLocation", vectorText(spec.frameLocation.data(), 3))
        ->SetAttribute("Parent", spec.parent.c_str());
    child(b, "Mass", formatNumber(spec.mass));
    child(b, "Inertia", vectorText(spec.inertia.data(), 6));
    child(b, "CenterOfMass", vectorText(spec.centerOfMass.data(), 3));
    return b;
}

XMLElement* addDof(io::Document& doc, const std::string& body, const DofSpec& spec,
                   std::string* error) {
    if (!checkNewName(doc, "DegreeOfFreedom", "degree of freedom", spec.name, error))
        return nullptr;
    XMLElement* b = findOfKind(doc, "RigidBody", body);
    if (!b) return refuse(error, "there is no body '" + body + "'");
    // After the body's last DOF (they act in the listed order), else after its FrameLocation.
    XMLElement* after = nullptr;
    for (auto* d : io::children(b, "DegreeOfFreedom")) after = d;
    if (!after) after = io::firstChild(b, "FrameLocation");
    XMLElement* d = doc.xml().NewElement("DegreeOfFreedom");
    if (after) b->InsertAfterChild(after, d);
    else b->InsertFirstChild(d);
    d->SetAttribute("Name", spec.name.c_str());
    d->SetAttribute("Type", spec.rotation ? "Rotation" : "Translation");
    child(d, "Axis", vectorText(spec.axis.data(), 3));
    child(d, "State", formatNumber(spec.position) + " 0")->SetAttribute("Type", "Kinematic");
    child(d, "Locked", spec.locked ? "true" : "false");
    return d;
}

XMLElement* addNeuron(io::Document& doc, const NeuronSpec& spec, std::string* error) {
    if (!checkNewName(doc, "Neuron", "neuron", spec.name, error)) return nullptr;
    XMLElement* n = section(doc, "Neurons")->InsertNewChildElement("Neuron");
    n->SetAttribute("Name", spec.name.c_str());
    child(n, "EqCCost", formatNumber(spec.eqCCost));
    child(n, "EqBounds", formatNumber(spec.eqLower) + " " + formatNumber(spec.eqUpper));
    child(n, "OutputBounds", formatNumber(spec.outputLower) + " " + formatNumber(spec.outputUpper));
    XMLElement* synapse = child(n, "Synapse", formatNumber(spec.synapse) + " 0");
    synapse->SetAttribute("Name", "synapse1");
    synapse->SetAttribute("Type", "constant");
    return n;
}

XMLElement* addMuscle(io::Document& doc, const MuscleSpec& spec, std::string* error) {
    if (!checkNewName(doc, "Muscle", "muscle", spec.name, error)) return nullptr;
    const std::string neuron = spec.neuron.empty() ? motorNeuronName(spec.name) : spec.neuron;
    for (char c : neuron)
        if (std::isspace(static_cast<unsigned char>(c)))
            return refuse(error, "'" + neuron + "': a name cannot hold spaces");
    for (const auto& p : spec.path)
        if (!bodyExists(doc, p.body))
            return refuse(error,
                          "there is no body '" + p.body + "' for a point of '" + spec.name + "'");
    // The curves: as asked, else the file's, else the tutorial's.
    std::string curves[3] = {spec.activeForceLength, spec.passiveForceLength, spec.forceVelocity};
    const auto splines = allOf(doc, "Functions", "Spline");
    const char* keys[3] = {"active", "passive", "velocity"};
    bool addTutorial = false;
    for (int k = 0; k < 3; ++k) {
        if (!curves[k].empty()) {
            if (!taken(doc, "Spline", curves[k]))
                return refuse(error, "there is no spline '" + curves[k] + "'");
            continue;
        }
        for (const auto* sp : splines)
            if (curves[k].empty() &&
                io::toLower(io::nameOf(sp)).find(keys[k]) != std::string::npos &&
                (k != 0 || io::toLower(io::nameOf(sp)).find("passive") == std::string::npos))
                curves[k] = io::nameOf(sp);
        if (curves[k].empty() && splines.size() >= 3) curves[k] = io::nameOf(splines[k]);
        if (curves[k].empty()) addTutorial = true;
    }
    if (addTutorial) {
        for (int k = 0; k < 3; ++k) {
            if (!curves[k].empty()) continue;
            const TutorialCurve& t = kTutorialCurves[k];
            const std::string name = freeName(doc, "Spline", t.name);
            XMLElement* sp = section(doc, "Functions")->InsertNewChildElement("Spline");
            sp->SetAttribute("Name", name.c_str());
            sp->SetAttribute("Type", "NaturalCubic");
            child(sp, "ConstraintA", "0.");
            child(sp, "ConstraintB", "0.");
            child(sp, "ControlPoints", std::string("\n") + t.points);
            curves[k] = name;
        }
    }
    if (!taken(doc, "Neuron", neuron)) {
        NeuronSpec n;
        n.name = neuron;
        SINEW_ASSERT(addNeuron(doc, n, nullptr), "a free neuron name can be added");
    }
    XMLElement* m = section(doc, "Muscles")->InsertNewChildElement("Muscle");
    m->SetAttribute("Name", spec.name.c_str());
    child(m, "MotorNeuron", neuron);
    child(m, "MaxForce", formatNumber(spec.maxForce));
    XMLElement* model = m->InsertNewChildElement("Model");
    model->SetAttribute("Type", "Zajac");
    child(model, "TendonSlackLength", formatNumber(spec.tendonSlackLength));
    child(model, "OptimalFiberLength", formatNumber(spec.optimalFiberLength));
    child(model, "PennationAngle", formatNumber(spec.pennationAngle));
    child(model, "PassiveDamping", formatNumber(spec.passiveDamping));
    child(model, "Timescale", formatNumber(spec.timescale));
    XMLElement* refs = model->InsertNewChildElement("FunctionReferences");
    child(refs, "ActiveForceLength", curves[0]);
    child(refs, "PassiveForceLength", curves[1]);
    child(refs, "ActiveForceVelocity", curves[2]);
    XMLElement* path = model->InsertNewChildElement("MusclePath");
    for (const auto& p : spec.path)
        child(path, "Point", vectorText(p.location.data(), 3))
            ->SetAttribute("Parent", p.body.c_str());
    return m;
}

namespace {

// The muscle a path point edit is for, null (said) when it or the point's body is missing.
XMLElement* muscleForPoint(io::Document& doc, const std::string& muscle, const PathPointSpec& point,
                           std::string* error) {
    XMLElement* m = doc.root() ? findOfKind(doc, "Muscle", muscle) : nullptr;
    if (!m) return refuse(error, "there is no muscle '" + muscle + "'");
    if (!bodyExists(doc, point.body)) return refuse(error, "there is no body '" + point.body + "'");
    return m;
}

}  // namespace

bool insertPathPoint(io::Document& doc, const std::string& muscle, int index,
                     const PathPointSpec& point, std::string* error) {
    XMLElement* m = muscleForPoint(doc, muscle, point, error);
    if (!m) return false;
    XMLElement* path = musclePath(m);
    if (!path) {
        XMLElement* model = io::firstChild(m, "Model");
        if (!model) return fail(error, "muscle '" + muscle + "' has no <Model>");
        path = model->InsertNewChildElement("MusclePath");
    }
    const auto points = io::children(path, "Point");
    XMLElement* e = doc.xml().NewElement("Point");
    if (index < 0 || index >= static_cast<int>(points.size())) {
        path->InsertEndChild(e);
    } else {
        XMLNode* previous = points[index]->PreviousSibling();
        if (previous) path->InsertAfterChild(previous, e);
        else path->InsertFirstChild(e);
    }
    e->SetAttribute("Parent", point.body.c_str());
    io::setText(e, vectorText(point.location.data(), 3));
    return true;
}

bool setPathPoint(io::Document& doc, const std::string& muscle, int index,
                  const PathPointSpec& point, std::string* error) {
    XMLElement* m = muscleForPoint(doc, muscle, point, error);
    if (!m) return false;
    XMLElement* path = musclePath(m);
    const auto points = path ? io::children(path, "Point") : std::vector<XMLElement*>{};
    if (index < 0 || index >= static_cast<int>(points.size()))
        return fail(error,
                    "muscle '" + muscle + "' has no path point " + std::to_string(index + 1));
    io::setAttribute(points[index], "Parent", point.body.c_str());
    io::setText(points[index], vectorText(point.location.data(), 3));
    return true;
}

std::vector<std::string> referencesTo(const io::Document& doc, const XMLElement* e) {
    std::vector<std::string> out;
    const XMLElement* root = doc.root();
    if (!root || !e) return out;
    const std::string name = io::nameOf(e);
    if (name.empty()) return out;
    std::function<void(const XMLElement*)> walk;
    if (isTag(e, "RigidBody")) {
        walk = [&](const XMLElement* x) {
            const char* parent = io::attribute(x, "Parent");
            if (parent && io::equalsIgnoreCase(parent, name)) {
                if (isTag(x, "FrameLocation") && x->Parent() == e) {
                    // its own FrameLocation names its parent, not itself
                } else if (isTag(x, "Point")) {
                    int k = 1;
                    for (const XMLElement* p = x->PreviousSiblingElement("Point"); p;
                         p = p->PreviousSiblingElement("Point"))
                        ++k;
                    for (const XMLNode* n = x; n && n->ToElement(); n = n->Parent())
                        if (isTag(n->ToElement(), "Muscle")) {
                            out.push_back("Muscle " + io::nameOf(n->ToElement()) + " (path point " +
                                          std::to_string(k) + ")");
                            break;
                        }
                } else if (isTag(x, "FrameLocation")) {
                    out.push_back(describe(x) + " (its FrameLocation Parent)");
                } else {
                    out.push_back(describe(x) + " (" + x->Name() + " Parent)");
                }
            }
            for (const XMLElement* c = x->FirstChildElement(); c; c = c->NextSiblingElement())
                walk(c);
        };
        walk(root);
    } else if (isTag(e, "Neuron")) {
        for (const auto* m : allOf(doc, "Muscles", "Muscle"))
            for (const auto* ref : io::children(m, "MotorNeuron"))
                if (io::equalsIgnoreCase(trimmed(io::textOf(ref)), name) ||
                    io::equalsIgnoreCase(io::nameOf(ref), name))
                    out.push_back("Muscle " + io::nameOf(m) + " (its MotorNeuron)");
    } else if (isTag(e, "Spline")) {
        for (const auto* m : allOf(doc, "Muscles", "Muscle"))
            for (const auto* model : io::children(m, "Model"))
                for (const auto* refs : io::children(model, "FunctionReferences"))
                    for (const XMLElement* ref = refs->FirstChildElement(); ref;
                         ref = ref->NextSiblingElement())
                        if (io::equalsIgnoreCase(trimmed(io::textOf(ref)), name))
                            out.push_back("Muscle " + io::nameOf(m) + " (its " + ref->Name() + ")");
        for (const auto* p : sameKind(doc, "Perturbation"))
            for (const auto* sp : io::children(p, "ShapeParameters")) {
                const char* type = io::attribute(sp, "Type");
                if (!type) type = io::attribute(sp, "Parent");
                if (type && io::equalsIgnoreCase(type, name)) {
                    out.push_back("Perturbation " + io::nameOf(p) + " (its shape)");
                    break;
                }
            }
    } else if (isTag(e, "DegreeOfFreedom")) {
        for (const auto* p : sameKind(doc, "Perturbation"))
            for (const auto* ref : io::children(p, "DegreeOfFreedom"))
                if (io::equalsIgnoreCase(trimmed(io::textOf(ref)), name))
                    out.push_back("Perturbation " + io::nameOf(p) + " (the DOF it moves)");
    }
    return out;
}

XMLElement* feedbackSynapse(io::Document& doc, const std::string& neuron, int index) {
    XMLElement* n = doc.root() ? findNeuron(doc, neuron) : nullptr;
    if (!n || index < 0) return nullptr;
    for (auto* s : io::children(n, "Synapse")) {
        const char* type = io::attribute(s, "Type");
        if (type && io::equalsIgnoreCase(type, "treevalue") && index-- == 0) return s;
    }
    return nullptr;
}

namespace {

void writeFeedbackSynapse(XMLElement* s, const FeedbackSynapseSpec& spec) {
    s->SetAttribute("Name", spec.path.c_str());
    s->SetAttribute("Type", "treevalue");
    io::setText(s, formatNumber(spec.gain) + " " + formatNumber(spec.delay));
}

// "no neuron 'x'" or "neuron x has no feedback synapse 3 (it has 2)".
std::string missingSynapse(io::Document& doc, const std::string& neuron, int index) {
    XMLElement* n = doc.root() ? findNeuron(doc, neuron) : nullptr;
    if (!n) return "there is no neuron named '" + neuron + "'";
    int count = 0;
    while (feedbackSynapse(doc, neuron, count)) ++count;
    return "neuron " + neuron + " has no feedback synapse " + std::to_string(index + 1) +
           " (it has " + std::to_string(count) + ")";
}

}  // namespace

XMLElement* addFeedbackSynapse(io::Document& doc, const std::string& neuron,
                               const FeedbackSynapseSpec& spec, std::string* error) {
    XMLElement* n = doc.root() ? findNeuron(doc, neuron) : nullptr;
    if (!n) return refuse(error, "there is no neuron named '" + neuron + "'");
    XMLElement* after = nullptr;
    for (auto* s : io::children(n, "Synapse")) after = s;
    XMLElement* s = doc.xml().NewElement("Synapse");
    if (after) n->InsertAfterChild(after, s);
    else n->InsertEndChild(s);
    writeFeedbackSynapse(s, spec);
    return s;
}

bool setFeedbackSynapse(io::Document& doc, const std::string& neuron, int index,
                        const FeedbackSynapseSpec& spec, std::string* error) {
    XMLElement* s = feedbackSynapse(doc, neuron, index);
    if (!s) return fail(error, missingSynapse(doc, neuron, index));
    writeFeedbackSynapse(s, spec);
    return true;
}

bool removeFeedbackSynapse(io::Document& doc, const std::string& neuron, int index,
                           std::string* error) {
    XMLElement* s = feedbackSynapse(doc, neuron, index);
    if (!s) return fail(error, missingSynapse(doc, neuron, index));
    s->Parent()->DeleteChild(s);
    return true;
}

namespace {

// By neuron, last index first within each, so that removing one leaves the others' indices.
bool removalOrder(const FeedbackSynapseRef& a, const FeedbackSynapseRef& b) {
    return a.neuron != b.neuron ? a.neuron < b.neuron : a.index > b.index;
}

}  // namespace

bool changeFeedbackSynapses(io::Document& doc, const std::vector<FeedbackSynapseChange>& changes,
                            std::string* error) {
    for (const auto& c : changes)
        if (!feedbackSynapse(doc, c.synapse.neuron, c.synapse.index))
            return fail(error, missingSynapse(doc, c.synapse.neuron, c.synapse.index));
    for (const auto& c : changes)
        if (!findNeuron(doc, c.to)) return fail(error, "there is no neuron named '" + c.to + "'");
    std::vector<FeedbackSynapseChange> sorted = changes;
    std::sort(sorted.begin(), sorted.end(),
              [](const FeedbackSynapseChange& a, const FeedbackSynapseChange& b) {
                  return removalOrder(a.synapse, b.synapse);
              });
    for (const auto& c : sorted) {
        XMLElement* s = feedbackSynapse(doc, c.synapse.neuron, c.synapse.index);
        if (io::equalsIgnoreCase(c.synapse.neuron, c.to)) writeFeedbackSynapse(s, c.spec);
        else s->Parent()->DeleteChild(s);
    }
    bool all = true;  // (each neuron exists: checked above)
    for (const auto& c : sorted)
        if (!io::equalsIgnoreCase(c.synapse.neuron, c.to))
            all = addFeedbackSynapse(doc, c.to, c.spec, error) != nullptr && all;
    return all;
}

bool removeFeedbackSynapses(io::Document& doc, const std::vector<FeedbackSynapseRef>& synapses,
                            std::string* error) {
    for (const auto& r : synapses)
        if (!feedbackSynapse(doc, r.neuron, r.index))
            return fail(error, missingSynapse(doc, r.neuron, r.index));
    std::vector<FeedbackSynapseRef> sorted = synapses;
    std::sort(sorted.begin(), sorted.end(), removalOrder);
    sorted.erase(std::unique(sorted.begin(), sorted.end(),
                             [](const FeedbackSynapseRef& a, const FeedbackSynapseRef& b) {
                                 return a.neuron == b.neuron && a.index == b.index;
                             }),
                 sorted.end());
    for (const auto& r : sorted) {
        XMLElement* s = feedbackSynapse(doc, r.neuron, r.index);
        s->Parent()->DeleteChild(s);
    }
    return true;
}

bool removeElement(io::Document& doc, XMLElement* e, std::string* error, bool withNeuron) {
    if (!e || !e->Parent() || e == doc.root()) return fail(error, "this element cannot be deleted");
    const std::vector<std::string> refs = referencesTo(doc, e);
    if (!refs.empty()) {
        std::string list;
        for (std::size_t i = 0; i < refs.size(); ++i) list += (i ? ", " : "") + refs[i];
        return fail(error,
                    std::string(e->Name()) + " " + io::nameOf(e) + " cannot be deleted: " +
                        (refs.size() == 1 ? "1 element refers"
                                          : std::to_string(refs.size()) + " elements refer") +
                        " to it: " + list + ". Delete or change " +
                        (refs.size() == 1 ? "it" : "them") + " first.");
    }
    XMLElement* neuron = nullptr;
    if (withNeuron && isTag(e, "Muscle")) {
        std::string n;
        if (const XMLElement* ref = io::firstChild(e, "MotorNeuron")) n = trimmed(io::textOf(ref));
        if (XMLElement* candidate = n.empty() ? nullptr : findOfKind(doc, "Neuron", n)) {
            int users = 0;
            for (const auto* m : allOf(doc, "Muscles", "Muscle"))
                for (const auto* ref : io::children(m, "MotorNeuron"))
                    users += io::equalsIgnoreCase(trimmed(io::textOf(ref)), n);
            if (users == 1) neuron = candidate;
        }
    }
    e->Parent()->DeleteChild(e);
    if (neuron) neuron->Parent()->DeleteChild(neuron);
    return true;
}

// ---------------------------------------------------------------------------------------
// Perturbations

namespace {

const char* const kShapes[] = {"SquarePulse", "GaussianPulse", "SineWave", "RampAndHold"};

std::string rowsText(const std::vector<ShapeRow>& rows) {
    std::string out;
    for (std::size_t r = 0; r < rows.size(); ++r)
        out += (r ? "\n" : "") + vectorText(rows[r].data(), 3);
    return out;
}

// "no perturbation 'x'" or "perturbation push has no shape 3 (it has 1)".
std::string missingShape(io::Document& doc, const std::string& name, int index) {
    XMLElement* p = findPerturbation(doc, name);
    if (!p) return "there is no perturbation named '" + name + "'";
    const auto shapes = io::children(p, "ShapeParameters");
    return "perturbation " + io::nameOf(p) + " has no shape " + std::to_string(index + 1) +
           " (it has " + std::to_string(shapes.size()) + ")";
}

void writeShapeType(XMLElement* sp, const std::string& type) {
    // The original's other spelling goes: one Type, as the compiler reads it first.
    for (const auto* a = sp->FirstAttribute(); a;) {
        const auto* next = a->Next();
        if (io::equalsIgnoreCase(a->Name(), "Parent")) sp->DeleteAttribute(a->Name());
        a = next;
    }
    io::setAttribute(sp, "Type", type.c_str());
}

}  // namespace

XMLElement* findPerturbation(io::Document& doc, const std::string& name) {
    return doc.root() ? findOfKind(doc, "Perturbation", name) : nullptr;
}

XMLElement* addPerturbation(io::Document& doc, const PerturbationSpec& spec, std::string* error) {
    if (!checkNewName(doc, "Perturbation", "perturbation", spec.name, error)) return nullptr;
    XMLElement* env = section(doc, "Environment");
    XMLElement* list = io::firstChild(env, "Perturbations");
    if (!list) list = env->InsertNewChildElement("Perturbations");
    XMLElement* p = list->InsertNewChildElement("Perturbation");
    p->SetAttribute("Name", spec.name.c_str());
    p->SetAttribute("Type", spec.type.c_str());
    if (io::equalsIgnoreCase(spec.type, "Motion")) {
        child(p, "DegreeOfFreedom", spec.dof);
    } else {
        if (!spec.parent.empty()) p->SetAttribute("Parent", spec.parent.c_str());
        child(p, "ApplicationDirection", vectorText(spec.direction.data(), 3));
        if (!spec.pointBody.empty())
            child(p, "ApplicationPoint", vectorText(spec.point.data(), 3))
                ->SetAttribute("Parent", spec.pointBody.c_str());
        child(p, "EqWrench", vectorText(spec.eqWrench.data(), 3));
    }
    XMLElement* sp = child(p, "ShapeParameters", rowsText(spec.rows));
    sp->SetAttribute("Type", spec.shape.c_str());
    return p;
}

bool removePerturbation(io::Document& doc, const std::string& name, std::string* error) {
    XMLElement* p = findPerturbation(doc, name);
    if (!p) return fail(error, "there is no perturbation named '" + name + "'");
    p->Parent()->DeleteChild(p);
    return true;
}

XMLElement* perturbationShape(io::Document& doc, const std::string& name, int index) {
    XMLElement* p = findPerturbation(doc, name);
    if (!p || index < 0) return nullptr;
    const auto shapes = io::children(p, "ShapeParameters");
    return index < static_cast<int>(shapes.size()) ? shapes[index] : nullptr;
}

bool setPerturbationShape(io::Document& doc, const std::string& name, int index,
                          const std::string& type, std::string* error) {
    XMLElement* sp = perturbationShape(doc, name, index);
    if (!sp) return fail(error, missingShape(doc, name, index));
    if (trimmed(type).empty()) return fail(error, "a shape needs a type");
    writeShapeType(sp, trimmed(type));
    return true;
}

bool setPerturbationRows(io::Document& doc, const std::string& name, int index,
                         const std::vector<ShapeRow>& rows, std::string* error) {
    XMLElement* sp = perturbationShape(doc, name, index);
    if (!sp) return fail(error, missingShape(doc, name, index));
    io::setText(sp, rowsText(rows));
    return true;
}

XMLElement* addPerturbationShape(io::Document& doc, const std::string& name,
                                 const std::string& type, const std::vector<ShapeRow>& rows,
                                 std::string* error) {
    XMLElement* p = findPerturbation(doc, name);
    if (!p) return refuse(error, "there is no perturbation named '" + name + "'");
    XMLElement* after = nullptr;
    for (auto* s : io::children(p, "ShapeParameters")) after = s;
    XMLElement* sp = doc.xml().NewElement("ShapeParameters");
    if (after) p->InsertAfterChild(after, sp);
    else p->InsertEndChild(sp);
    writeShapeType(sp, trimmed(type));
    io::setText(sp, rowsText(rows));
    return sp;
}

bool removePerturbationShape(io::Document& doc, const std::string& name, int index,
                             std::string* error) {
    XMLElement* sp = perturbationShape(doc, name, index);
    if (!sp) return fail(error, missingShape(doc, name, index));
    XMLElement* p = sp->Parent()->ToElement();
    if (io::children(p, "ShapeParameters").size() == 1)
        return fail(error, "perturbation " + io::nameOf(p) +
                               " has no other shape (a perturbation needs one); delete the "
                               "perturbation instead");
    p->DeleteChild(sp);
    return true;
}

std::vector<ShapeRow> shapeRows(const XMLElement* shape) {
    std::vector<ShapeRow> rows;
    if (!shape) return rows;
    std::istringstream in(io::textOf(shape));
    std::vector<double> v;
    std::string word;
    while (in >> word) {
        char* end = nullptr;
        const double x = std::strtod(word.c_str(), &end);
        if (end != word.c_str() + word.size()) return {};
        v.push_back(x);
    }
    for (std::size_t i = 0; i + 2 < v.size(); i += 3) rows.push_back({v[i], v[i + 1], v[i + 2]});
    return rows;
}

std::array<std::string, 3> shapeRowMeaning(const std::string& type) {
    const std::string t = trimmed(type);
    if (io::equalsIgnoreCase(t, kShapes[0])) return {"start (s)", "duration (s)", "amplitude"};
    if (io::equalsIgnoreCase(t, kShapes[1]))
        return {"centre (s)", "standard deviation (s)", "amplitude"};
    if (io::equalsIgnoreCase(t, kShapes[2])) return {"frequency (Hz)", "phase (rad)", "amplitude"};
    if (io::equalsIgnoreCase(t, kShapes[3])) return {"start (s)", "duration (s)", "distance"};
    return {"delay (s)", "time scale", "gain"};
}

bool setPerturbationVector(io::Document& doc, const std::string& name, const char* tag,
                           const std::array<double, 3>& v, std::string* error) {
    XMLElement* p = findPerturbation(doc, name);
    if (!p) return fail(error, "there is no perturbation named '" + name + "'");
    const bool known = io::equalsIgnoreCase(tag, "ApplicationDirection") ||
                       io::equalsIgnoreCase(tag, "ApplicationPoint") ||
                       io::equalsIgnoreCase(tag, "EqWrench");
    if (!known) return fail(error, std::string("a perturbation has no 3-vector ") + tag);
    XMLElement* e = io::firstChild(p, tag);
    if (!e) {  // before the shapes, as the files write it
        e = doc.xml().NewElement(tag);
        XMLElement* first = io::firstChild(p, "ShapeParameters");
        XMLNode* previous = first ? first->PreviousSibling() : p->LastChild();
        if (previous) p->InsertAfterChild(previous, e);
        else p->InsertFirstChild(e);
    }
    io::setText(e, vectorText(v.data(), 3));
    return true;
}

// ---------------------------------------------------------------------------------------
// Edits of an element named by its path

namespace {

// The element at path in doc, or null with "...: no such element".
XMLElement* at(io::Document& doc, const io::ElementPath& path, std::string* error) {
    XMLElement* e = path.resolve(doc);
    if (!e)
        fail(error, (path.empty() ? std::string("the element") : path.toString()) +
                        ": no such element (it was removed or renamed)");
    return e;
}

}  // namespace

bool renameElement(io::Document& doc, const io::ElementPath& path, const std::string& newName,
                   std::string* error) {
    XMLElement* e = at(doc, path, error);
    return e && renameElement(doc, e, newName, error);
}

bool setAttributesFromText(io::Document& doc, const io::ElementPath& path, const std::string& text,
                           std::string* error) {
    XMLElement* e = at(doc, path, error);
    return e && setAttributesFromText(e, text, error);
}

bool setElementText(io::Document& doc, const io::ElementPath& path, const std::string& text,
                    std::string* error) {
    XMLElement* e = at(doc, path, error);
    if (!e) return false;
    io::setText(e, text);
    return true;
}

bool setFeedbackSource(io::Document& doc, const io::ElementPath& synapse, const std::string& source,
                       std::string* error) {
    XMLElement* e = at(doc, synapse, error);
    if (!e) return false;
    const char* type = io::attribute(e, "Type");
    if (!isTag(e, "Synapse") || !type || !io::equalsIgnoreCase(type, "treevalue"))
        return fail(error,
                    io::pathOf(e) + " is not a feedback synapse (Synapse Type=\"treevalue\")");
    io::setAttribute(e, "Name", source.c_str());
    return true;
}

bool removeElement(io::Document& doc, const io::ElementPath& path, std::string* error,
                   bool withNeuron) {
    XMLElement* e = at(doc, path, error);
    return e && removeElement(doc, e, error, withNeuron);
}

}  // namespace sinew::model
