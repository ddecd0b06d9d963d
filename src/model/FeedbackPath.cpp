#include "sinew/model/FeedbackPath.h"

#include <algorithm>
#include <cctype>

#include "sinew/io/Document.h"
#include "sinew/model/ClosestName.h"

namespace sinew::model {

namespace {

struct Quantity {
    const char* shortName;  // in the short form
    const char* treeName;   // the tree path's last tag
    SignalKind kind;
};

// Per kind of object, its quantities. DOFs: the tree path reads State (see below).
const std::vector<Quantity> kDofQuantities{{"position", "State", SignalKind::DofPosition},
                                           {"velocity", "", SignalKind::DofVelocity}};
const std::vector<Quantity> kMuscleQuantities{
    {"length", "Length", SignalKind::MuscleLength},
    {"velocity", "Velocity", SignalKind::MuscleVelocity},
    {"fiber_length", "FiberLength", SignalKind::MuscleFiberLength},
    {"force", "Force", SignalKind::MuscleForce},
    {"activation", "Activation", SignalKind::MuscleActivation}};
const std::vector<Quantity> kNeuronQuantities{{"output", "Output", SignalKind::NeuronOutput}};

enum class Object { Dof, Muscle, Neuron };

Object objectOf(SignalKind k) {
    switch (k) {
        case SignalKind::DofPosition:
        case SignalKind::DofVelocity: return Object::Dof;
        case SignalKind::NeuronOutput: return Object::Neuron;
        default: return Object::Muscle;
    }
}

const std::vector<Quantity>& quantitiesOf(Object o) {
    return o == Object::Dof      ? kDofQuantities
           : o == Object::Muscle ? kMuscleQuantities
                                 : kNeuronQuantities;
}

const char* objectWord(Object o) {
    return o == Object::Dof ? "degree of freedom" : o == Object::Muscle ? "muscle" : "neuron";
}

std::string quantityList(Object o) {
    std::string s;
    const auto& q = quantitiesOf(o);
    for (size_t i = 0; i < q.size(); ++i)
        s += std::string(i ? (i + 1 == q.size() ? " or " : ", ") : "") + q[i].shortName;
    return s;
}

std::vector<std::string> dofNames(const Model& m) {
    std::vector<std::string> out;
    for (const auto& r : m.dofOrder()) out.push_back(m.dof(r).name);
    return out;
}

std::vector<std::string> namesOf(const Model& m, Object o) {
    std::vector<std::string> out;
    if (o == Object::Dof) return dofNames(m);
    if (o == Object::Muscle)
        for (const auto& x : m.muscles) out.push_back(x.name);
    else
        for (const auto& x : m.neurons) out.push_back(x.name);
    return out;
}

// The index of the named object (case-insensitive), or -1 with a message.
int findObject(const Model& m, Object o, const std::string& name, std::string* error) {
    int i = -1;
    if (o == Object::Dof) {
        const auto order = m.dofOrder();
        for (size_t k = 0; k < order.size() && i < 0; ++k)
            if (io::equalsIgnoreCase(m.dof(order[k]).name, name)) i = static_cast<int>(k);
    } else {
        i = o == Object::Muscle ? m.findMuscle(name) : m.findNeuron(name);
    }
    if (i < 0 && error) {
        *error = std::string("no ") + objectWord(o) + " named '" + name + "'";
        const std::string hint = closestName(name, namesOf(m, o));
        if (!hint.empty()) *error += "; did you mean '" + hint + "'?";
    }
    return i;
}

std::optional<SignalKind> shortQuantity(Object o, const std::string& q, std::string* error) {
    for (const auto& x : quantitiesOf(o))
        if (io::equalsIgnoreCase(x.shortName, q)) return x.kind;
    if (error)
        *error = std::string("a ") + objectWord(o) + " has no quantity '" + q + "' (" +
                 quantityList(o) + ")";
    return std::nullopt;
}

std::optional<Signal> resolveShort(const Model& m, const std::string& path, std::string* error) {
    const size_t colon = path.find(':');
    const std::string kind = path.substr(0, colon), rest = path.substr(colon + 1);
    Object o;
    if (io::equalsIgnoreCase(kind, "dof")) o = Object::Dof;
    else if (io::equalsIgnoreCase(kind, "muscle")) o = Object::Muscle;
    else if (io::equalsIgnoreCase(kind, "neuron")) o = Object::Neuron;
    else {
        if (error) *error = "'" + kind + ":' is not a kind of source (dof:, muscle: or neuron:)";
        return std::nullopt;
    }
    const size_t dot = rest.rfind('.');
    if (dot == std::string::npos || dot == 0) {
        if (error) *error = "expected " + kind + ":NAME.QUANTITY with QUANTITY " + quantityList(o);
        return std::nullopt;
    }
    const auto q = shortQuantity(o, rest.substr(dot + 1), error);
    if (!q) return std::nullopt;
    const int i = findObject(m, o, rest.substr(0, dot), error);
    if (i < 0) return std::nullopt;
    return Signal{*q, i};
}

// One tag of a tree path: Tag, Tag['Attr=value'] or Tag[k].
struct Segment {
    std::string tag, attribute, value;
    int index = -1;
};

bool splitTree(const std::string& path, std::vector<Segment>& out, std::string* error) {
    std::string p = path;
    for (const char* prefix : {".^^.", "^^."})
        if (p.rfind(prefix, 0) == 0) {
            p = p.substr(std::string(prefix).size());
            break;
        }
    size_t i = 0;
    while (i < p.size()) {
        Segment s;
        while (i < p.size() && p[i] != '.' && p[i] != '[') s.tag += p[i++];
        if (s.tag.empty()) {
            if (error) *error = "an empty tag at character " + std::to_string(i + 1);
            return false;
        }
        if (i < p.size() && p[i] == '[') {
            // Up to the matching ']', outside quotes.
            size_t j = i + 1;
            char quote = 0;
            std::string inside;
            for (; j < p.size(); ++j) {
                if (quote) {
                    if (p[j] == quote) quote = 0;
                    else inside += p[j];
                } else if (p[j] == '\'' || p[j] == '"') {
                    quote = p[j];
                } else if (p[j] == ']') {
                    break;
                } else {
                    inside += p[j];
                }
            }
            if (j >= p.size()) {
                if (error) *error = "'[' after " + s.tag + " is not closed";
                return false;
            }
            const size_t eq = inside.find('=');
            if (eq == std::string::npos) {
                if (inside.empty() || !std::all_of(inside.begin(), inside.end(), ::isdigit)) {
                    if (error)
                        *error = "[" + inside + "] after " + s.tag +
                                 " is neither ['Name=...'] nor an index";
                    return false;
                }
                s.index = std::stoi(inside.substr(0, 6));
            } else {
                s.attribute = inside.substr(0, eq);
                s.value = inside.substr(eq + 1);
            }
            i = j + 1;
        }
        out.push_back(std::move(s));
        if (i < p.size()) {
            if (p[i] != '.') {
                if (error) *error = "expected '.' after " + out.back().tag;
                return false;
            }
            ++i;
            if (i == p.size()) {
                if (error) *error = "the path ends in '.'";
                return false;
            }
        }
    }
    return true;
}

std::optional<Signal> resolveTree(const Model& m, const std::string& path, std::string* error) {
    std::vector<Segment> seg;
    if (!splitTree(path, seg, error)) return std::nullopt;
    auto fail = [&](const std::string& msg) -> std::optional<Signal> {
        if (error) *error = msg;
        return std::nullopt;
    };
    auto is = [&](size_t k, const char* tag) {
        return k < seg.size() && io::equalsIgnoreCase(seg[k].tag, tag);
    };
    // The Name a segment selects, or "" with a message.
    auto named = [&](size_t k) -> std::string {
        if (seg[k].attribute.empty() || !io::equalsIgnoreCase(seg[k].attribute, "Name")) {
            if (error) *error = seg[k].tag + " needs ['Name=...'] to say which one";
            return {};
        }
        return seg[k].value;
    };
    if (!is(0, "NeuromechanicFile"))
        return fail("a tree path starts at NeuromechanicFile (.^^.NeuromechanicFile.Bodies...)");
    if (is(1, "Bodies")) {
        if (!is(2, "RigidBody") || !is(3, "DegreeOfFreedom") || seg.size() != 5)
            return fail("expected ...Bodies.RigidBody['Name=B'].DegreeOfFreedom['Name=D'].State");
        const std::string body = named(2), dof = named(3);
        if (body.empty() || dof.empty()) return std::nullopt;
        const int b = m.findBody(body);
        if (b < 0) {
            std::vector<std::string> names;
            for (const auto& x : m.bodies) names.push_back(x.name);
            const std::string hint = closestName(body, names);
            return fail("no body named '" + body + "'" +
                        (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
        }
        const int d = findObject(m, Object::Dof, dof, error);
        if (d < 0) return std::nullopt;
        const auto ref = m.dofOrder()[d];
        if (ref.body != b)
            return fail("the degree of freedom '" + m.dof(ref).name + "' belongs to body '" +
                        m.bodies[ref.body].name + "', not '" + m.bodies[b].name + "'");
        if (!is(4, "State"))
            return fail(
                "a degree of freedom's tree path ends in State (the position) or "
                "State[1] (the velocity), not " +
                seg[4].tag);
        if (seg[4].index > 1)
            return fail("State[" + std::to_string(seg[4].index) +
                        "]: State holds 2 numbers, [0] the position and [1] the velocity");
        return Signal{seg[4].index == 1 ? SignalKind::DofVelocity : SignalKind::DofPosition, d};
    }
    for (const Object o : {Object::Muscle, Object::Neuron}) {
        const char* section = o == Object::Muscle ? "Muscles" : "Neurons";
        const char* element = o == Object::Muscle ? "Muscle" : "Neuron";
        if (!is(1, section)) continue;
        if (!is(2, element) || seg.size() != 4)
            return fail(std::string("expected ...") + section + "." + element +
                        "['Name=" + (o == Object::Muscle ? "M'].Length" : "N'].Output"));
        const std::string name = named(2);
        if (name.empty()) return std::nullopt;
        const int i = findObject(m, o, name, error);
        if (i < 0) return std::nullopt;
        std::string list;
        for (const auto& q : quantitiesOf(o)) {
            if (io::equalsIgnoreCase(q.treeName, seg[3].tag)) return Signal{q.kind, i};
            list += std::string(list.empty() ? "" : ", ") + q.treeName;
        }
        return fail(std::string("a ") + objectWord(o) + "'s tree path ends in one of " + list +
                    ", not " + seg[3].tag);
    }
    return fail("a tree path names NeuromechanicFile.Bodies..., .Muscles... or .Neurons..., not " +
                (seg.size() > 1 ? seg[1].tag : std::string("nothing")));
}

}  // namespace

std::optional<Signal> resolveFeedbackPath(const Model& model, const std::string& path,
                                          std::string* error) {
    std::string p = path;
    p.erase(0, p.find_first_not_of(" \t\r\n"));
    p.erase(p.find_last_not_of(" \t\r\n") + 1);
    std::string why;
    std::optional<Signal> s;
    if (p.empty()) why = "the path is empty";
    else if (p.find(':') != std::string::npos && p.find('[') == std::string::npos)
        s = resolveShort(model, p, &why);
    else s = resolveTree(model, p, &why);
    if (s) return s;
    if (error) {
        *error = "cannot read the source '" + p + "': " + why;
        // A misspelt path as a whole: the closest valid one, unless the reason named it.
        if (why.find("did you mean") == std::string::npos) {
            const std::string hint = closestName(p, feedbackSources(model));
            if (!hint.empty()) *error += "; did you mean '" + hint + "'?";
        }
    }
    return std::nullopt;
}

std::string shortPath(const Model& model, const Signal& s) {
    const Object o = objectOf(s.kind);
    const auto names = namesOf(model, o);
    const std::string name =
        s.index >= 0 && s.index < static_cast<int>(names.size()) ? names[s.index] : "?";
    const char* kind = o == Object::Dof ? "dof:" : o == Object::Muscle ? "muscle:" : "neuron:";
    for (const auto& q : quantitiesOf(o))
        if (q.kind == s.kind) return kind + name + "." + q.shortName;
    return kind + name;
}

std::vector<std::string> feedbackSources(const Model& model) {
    std::vector<std::string> out;
    for (const Object o : {Object::Dof, Object::Muscle, Object::Neuron}) {
        const int n = static_cast<int>(namesOf(model, o).size());
        for (int i = 0; i < n; ++i)
            for (const auto& q : quantitiesOf(o)) out.push_back(shortPath(model, {q.kind, i}));
    }
    return out;
}

std::string signalUnit(const Model& model, const Signal& s) {
    const auto order = model.dofOrder();
    const bool rotation = objectOf(s.kind) == Object::Dof && s.index >= 0 &&
                          s.index < static_cast<int>(order.size()) &&
                          model.dof(order[s.index]).type == DofType::Rotation;
    switch (s.kind) {
        case SignalKind::DofPosition: return rotation ? "rad" : "m";
        case SignalKind::DofVelocity: return rotation ? "rad/s" : "m/s";
        case SignalKind::MuscleLength: return "m";
        case SignalKind::MuscleVelocity: return "m/s";
        case SignalKind::MuscleForce: return "N";
        default: return "";
    }
}

int instantNeuronInput(const Model& model, const FeedbackSynapse& s) {
    if (s.delay > 0) return -1;
    if (s.source.kind == SignalKind::NeuronOutput) return s.source.index;
    if (s.source.kind == SignalKind::MuscleActivation || s.source.kind == SignalKind::MuscleForce) {
        if (s.source.index < 0 || s.source.index >= static_cast<int>(model.muscles.size()))
            return -1;
        const int n = model.muscles[s.source.index].neuron;
        if (n >= 0 && !model.neurons[n].activationTimeConstant) return n;
    }
    return -1;
}

std::vector<int> neuronEvaluationOrder(const Model& model, std::vector<int>* loop) {
    // Depth-first, iteratively: 0 unvisited, 1 on the current path, 2 placed.
    const int n = static_cast<int>(model.neurons.size());
    std::vector<char> state(n, 0);
    std::vector<int> order;
    order.reserve(n);
    struct Frame {
        int neuron;
        size_t next;  // the next synapse to follow
    };
    std::vector<Frame> stack;
    for (int start = 0; start < n; ++start) {
        if (state[start]) continue;
        stack.push_back({start, 0});
        state[start] = 1;
        while (!stack.empty()) {
            Frame& f = stack.back();
            const auto& syn = model.neurons[f.neuron].feedback;
            if (f.next == syn.size()) {
                state[f.neuron] = 2;
                order.push_back(f.neuron);
                stack.pop_back();
                continue;
            }
            const int input = instantNeuronInput(model, syn[f.next++]);
            if (input < 0 || input >= n || state[input] == 2) continue;
            if (state[input] == 1) {
                if (loop) {
                    loop->clear();
                    size_t k = 0;
                    while (stack[k].neuron != input) ++k;
                    for (; k < stack.size(); ++k) loop->push_back(stack[k].neuron);
                }
                return {};
            }
            state[input] = 1;
            stack.push_back({input, 0});
        }
    }
    return order;
}

bool hasFeedback(const Model& model) {
    for (const auto& n : model.neurons)
        if (!n.feedback.empty()) return true;
    return false;
}

double longestDelay(const Model& model) {
    double d = 0;
    for (const auto& n : model.neurons)
        for (const auto& s : n.feedback) d = std::max(d, s.delay);
    return d;
}

double shortestDelay(const Model& model) {
    double d = 0;
    for (const auto& n : model.neurons)
        for (const auto& s : n.feedback)
            if (s.delay > 0 && (d == 0 || s.delay < d)) d = s.delay;
    return d;
}

}  // namespace sinew::model
