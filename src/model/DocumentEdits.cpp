#include "sinew/model/DocumentEdits.h"

#include <cctype>
#include <cstring>
#include <charconv>
#include <functional>
#include <sstream>

namespace sinew::model {

using tinyxml2::XMLElement;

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
        } else if (isTag(e, "DegreeOfFreedom") || isTag(e, "Muscle")) {
            // The columns of recorded samples (<Dynamic>) are named after DOFs and muscles.
            const bool dof = isTag(e, "DegreeOfFreedom");
            const std::vector<std::pair<std::string, std::string>> renames =
                dof ? std::vector<std::pair<std::string, std::string>>{{old, newName},
                                                                       {old + "_velocity", newName + "_velocity"}}
                    : std::vector<std::pair<std::string, std::string>>{{old + "_force", newName + "_force"},
                                                                       {old + "_activation", newName + "_activation"}};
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

void setEquilibrationType(io::Document& doc, const std::string& type) {
    setParameter(doc, "EquilibrationType", type);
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

}  // namespace sinew::model
