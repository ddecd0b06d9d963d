#include "sinew/model/Compiler.h"
#include "sinew/model/ClosestName.h"
#include "sinew/model/FeedbackPath.h"
#include "sinew/model/Vocabulary.h"

#include "sinew/io/Document.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <unordered_map>

#include <Eigen/Eigenvalues>

namespace sinew::model {

using tinyxml2::XMLElement;
using io::equalsIgnoreCase;

namespace {

// Splits whitespace-separated text into numbers; false with the offending token.
bool parseNumbers(const std::string& text, std::vector<double>& out, std::string& bad) {
    out.clear();
    size_t i = 0;
    while (i < text.size()) {
        while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
        if (i >= text.size()) break;
        size_t j = i;
        while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
        std::string token = text.substr(i, j - i);
        const char* first = token.c_str();
        if (*first == '+') ++first;
        double v = 0;
        auto [ptr, ec] = std::from_chars(first, token.c_str() + token.size(), v);
        if (ec != std::errc() || ptr != token.c_str() + token.size() || !std::isfinite(v)) {
            bad = token;
            return false;
        }
        out.push_back(v);
        i = j;
    }
    return true;
}

std::string shorten(const std::string& s) {
    std::string t;
    for (char c : s) t += (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
    if (t.size() > 40) t = t.substr(0, 37) + "...";
    return t;
}

std::string formatValue(double v) {
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

std::string trimmed(std::string t) {
    t.erase(0, t.find_first_not_of(" \t\r\n"));
    t.erase(t.find_last_not_of(" \t\r\n") + 1);
    return t;
}

const char* parentTag(const XMLElement* e) {
    const auto* p = e->Parent() ? e->Parent()->ToElement() : nullptr;
    return p ? p->Name() : "";
}

// A kind's names, for uniqueness (case-insensitive) and lookups in O(1).
class NameIndex {
public:
    explicit NameIndex(const char* kind) : kind_(kind) {}
    // Adds name with its index and line; false (and the earlier line) when taken.
    bool add(const std::string& name, int index, int line, int* firstLine) {
        auto [it, inserted] = map_.emplace(io::toLower(name), std::pair{index, line});
        if (!inserted) *firstLine = it->second.second;
        return inserted;
    }
    int find(const std::string& name) const {
        auto it = map_.find(io::toLower(name));
        return it == map_.end() ? -1 : it->second.first;
    }
    const char* kind() const { return kind_; }

private:
    const char* kind_;
    std::unordered_map<std::string, std::pair<int, int>> map_;
};

class Compiler {
public:
    explicit Compiler(const io::Document& doc) : doc_(doc), file_(doc.path()) {}

    CompileResult run() {
        CompileResult result;
        const XMLElement* root = doc_.xml().RootElement();
        if (!root) {
            error(0, "the file has no root element; expected <NeuromechanicFile>");
        } else if (!doc_.root()) {
            error(root, std::string("root element is <") + root->Name() +
                            ">, expected <NeuromechanicFile>");
        } else {
            compileRoot(doc_.root());
        }
        result.diagnostics = std::move(diags_);
        if (!result.diagnostics.hasErrors()) result.model = std::move(model_);
        return result;
    }

private:
    // ---- diagnostics -------------------------------------------------------------------
    void error(int line, const std::string& msg) { diags_.error(file_, line, msg); }
    void error(const XMLElement* e, const std::string& msg) {
        diags_.error(file_, e ? e->GetLineNum() : 0, msg);
    }
    void warning(const XMLElement* e, const std::string& msg) {
        diags_.warning(file_, e ? e->GetLineNum() : 0, msg);
    }
    static std::string where(const XMLElement* e) { return io::pathOf(e); }

    // The vocabulary's rules for e's children: one warning per unknown child (its subtree
    // is not reported again), one per repeat of a single element, one error per missing
    // required element, one warning per known element Sinew does not use yet.
    void checkChildren(const XMLElement* e) {
        const auto specs = childrenOf(e->Name());
        std::vector<int> seen(specs.size(), 0);
        for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
            size_t k = 0;
            while (k < specs.size() && !equalsIgnoreCase(std::string(specs[k]->tag), c->Name()))
                ++k;
            if (k == specs.size()) {
                warning(c, std::string("unknown element <") + c->Name() + "> in " + where(e) +
                               "; kept in the file, ignored by Sinew");
                continue;
            }
            const ElementSpec& s = *specs[k];
            if (++seen[k] == 2 && s.occurs != Occurs::Repeated)
                warning(c, std::string("<") + c->Name() + "> given more than once in " + where(e) +
                               "; the first one is used");
            if (s.content == Content::Unsupported && seen[k] == 1)
                warning(c, std::string("<") + c->Name() + "> in " + where(e) +
                               " is not supported yet; kept in the file, ignored");
        }
        for (size_t k = 0; k < specs.size(); ++k) {
            if (!specs[k]->required() || seen[k]) continue;
            std::string tag(specs[k]->tag);
            for (const auto& a : specs[k]->attributes)
                if (a.required && a.choices.size() == 1)
                    tag += " " + std::string(a.name) + "=\"" + std::string(a.choices[0]) + "\"";
            error(e, where(e) + ": missing required element <" + tag + ">");
        }
    }

    // The first <tag> child (repeats were warned about by checkChildren).
    static const XMLElement* single(const XMLElement* parent, const char* tag) {
        return io::firstChild(parent, tag);
    }

    // e's vocabulary entry; the one for its Type when the element has one per type.
    static const ElementSpec& specOf(const XMLElement* e) {
        const char* type = io::attribute(e, "Type");
        if (const ElementSpec* s = findElement(parentTag(e), e->Name(), type ? type : ""))
            return *s;
        return element(parentTag(e), e->Name());
    }

    // ---- values ------------------------------------------------------------------------
    // e's numbers, checked against its vocabulary entry: count (or rows of columns),
    // finiteness and range. False (with an error) when any is wrong.
    bool numbers(const XMLElement* e, std::vector<double>& out) {
        const ElementSpec& spec = specOf(e);
        std::string bad;
        if (!parseNumbers(io::textOf(e), out, bad)) {
            error(e, where(e) + ": '" + shorten(bad) + "' is not a finite number");
            return false;
        }
        if (spec.count && out.size() != static_cast<size_t>(spec.count)) {
            error(e, where(e) + ": expected " + std::to_string(spec.count) +
                         (spec.count == 1 ? " number" : " numbers") + ", found " +
                         std::to_string(out.size()));
            return false;
        }
        if (!spec.count && spec.columns > 1 && out.size() % spec.columns != 0) {
            error(e, where(e) + ": expected rows of " + std::to_string(spec.columns) +
                         " numbers, found " + std::to_string(out.size()) + " numbers");
            return false;
        }
        for (size_t i = 0; i < out.size(); ++i) {
            const NumberField* field = i < spec.fields.size() ? &spec.fields[i] : nullptr;
            const Range& range = field ? field->range : spec.range;
            if (range.contains(out[i])) continue;
            std::string which(spec.tag);
            if (out.size() > 1)
                which += " (number " + std::to_string(i + 1) +
                         (field ? ", the " + std::string(field->name) : std::string()) + ")";
            const std::string_view unit = field ? field->unit : spec.unit;
            // A field's unit may be words ("neuron output per ..."): only short ones follow.
            const bool symbol = unit.find(' ') == std::string_view::npos;
            error(e, where(e) + ": " + which + " must be " + range.describe() +
                         (unit.empty() || !symbol ? "" : " " + std::string(unit)) + ", got " +
                         formatValue(out[i]));
            return false;
        }
        return true;
    }
    bool scalar(const XMLElement* e, double& out) {
        std::vector<double> v;
        if (!numbers(e, v)) return false;
        out = v[0];
        return true;
    }
    bool vector3(const XMLElement* e, Eigen::Vector3d& out) {
        std::vector<double> v;
        if (!numbers(e, v)) return false;
        out = Eigen::Vector3d(v[0], v[1], v[2]);
        return true;
    }
    bool optionalScalar(const XMLElement* parent, const char* tag, double& out) {
        const XMLElement* e = single(parent, tag);
        return !e || scalar(e, out);
    }
    bool boolean(const XMLElement* e, bool& out) {
        const std::string t = io::toLower(trimmed(io::textOf(e)));
        if (t == "true" || t == "1") out = true;
        else if (t == "false" || t == "0") out = false;
        else {
            error(e, where(e) + ": '" + shorten(t) + "' is not a boolean (true or false)");
            return false;
        }
        return true;
    }
    // The canonical spelling of e's text among its choices; nullopt with an error.
    std::optional<std::string_view> choice(const XMLElement* e) {
        const ElementSpec& spec = specOf(e);
        const std::string t = trimmed(io::textOf(e));
        if (auto c = matchChoice(spec, t)) return c;
        std::vector<std::string> names(spec.choices.begin(), spec.choices.end());
        std::string msg = where(e) + ": unknown " + std::string(spec.tag) + " '" + shorten(t) +
                          "' (expected " + listChoices(spec.choices) + ")";
        if (const std::string hint = closestName(t, names); !hint.empty())
            msg += "; did you mean '" + hint + "'?";
        error(e, msg);
        return std::nullopt;
    }
    // A Type attribute with choices: the canonical spelling, or nullopt with an error.
    std::optional<std::string_view> typeAttribute(const XMLElement* e, const char* what) {
        const AttributeSpec* spec = specOf(e).attribute("Type");
        const char* type = io::attribute(e, "Type");
        if (!type) {
            error(e, where(e) + ": missing Type attribute (expected " + listChoices(spec->choices) +
                         ")");
            return std::nullopt;
        }
        if (auto c = matchChoice(*spec, type)) return c;
        error(e, where(e) + ": unknown " + what + " Type '" + shorten(type) + "' (" +
                     (spec->choices.size() == 1 ? "supported: " : "expected ") +
                     listChoices(spec->choices) + ")");
        return std::nullopt;
    }
    // Required positive (or non-negative) scalar child: its absence was reported already.
    bool requiredScalar(const XMLElement* parent, const char* tag, double& out) {
        const XMLElement* e = single(parent, tag);
        return e && scalar(e, out);
    }

    // Name attribute, required and unique within its kind (case-insensitive).
    std::string uniqueName(const XMLElement* e, NameIndex& names, int index) {
        std::string name = io::nameOf(e);
        if (name.empty()) {
            error(e, where(e) + ": " + names.kind() + " has no Name attribute");
            return name;
        }
        int firstLine = 0;
        if (!names.add(name, index, e->GetLineNum(), &firstLine))
            error(e, std::string("duplicate ") + names.kind() + " name '" + name +
                         "' (names are case-insensitive; first defined on line " +
                         std::to_string(firstLine) + ")");
        return name;
    }

    std::string referenceMessage(const XMLElement* e, const std::string& what,
                                 const std::string& name, const std::vector<std::string>& names) {
        std::string msg = where(e) + ": unknown " + what + " '" + shorten(name) + "'";
        const std::string hint = closestName(name, names);
        if (!hint.empty()) msg += "; did you mean '" + hint + "'?";
        return msg;
    }
    template <class T>
    static std::vector<std::string> namesOf(const std::vector<T>& items) {
        std::vector<std::string> names;
        names.reserve(items.size());
        for (const auto& i : items) names.push_back(i.name);
        return names;
    }

    // A Parent attribute naming a body or ground: the body's index, kGround, or -2 with an
    // error when it names nothing.
    int parentBody(const XMLElement* e, const std::string& parent) {
        if (equalsIgnoreCase(parent, "ground")) return kGround;
        const int b = bodyIndex_.find(parent);
        if (b >= 0) return b;
        std::vector<std::string> names{"ground"};
        for (const auto& body : model_.bodies) names.push_back(body.name);
        error(e, referenceMessage(e, "Parent body", parent, names));
        return -2;
    }

    // ---- sections ----------------------------------------------------------------------
    void compileRoot(const XMLElement* root) {
        model_.file = file_;
        checkChildren(root);
        // Order matters for references: splines and bodies before muscles, neurons first.
        for (auto* s : io::children(root, "Functions")) compileFunctions(s);
        for (auto* s : io::children(root, "Parameters")) compileParameters(s);
        for (auto* s : io::children(root, "Environment")) compileEnvironment(s);
        for (auto* s : io::children(root, "Bodies")) collectBodies(s);
        resolveBodies();
        for (auto* s : io::children(root, "Neurons")) compileNeurons(s);
        for (auto* s : io::children(root, "Muscles")) compileMuscles(s);
        resolveFeedback();
        // Perturbations name bodies, DOFs and splines: read once those are.
        for (auto* env : io::children(root, "Environment"))
            for (auto* s : io::children(env, "Perturbations")) compilePerturbations(s);
    }

    // ---- perturbations -----------------------------------------------------------------
    void compilePerturbations(const XMLElement* section) {
        checkChildren(section);
        for (auto* e : io::children(section, "Perturbation")) {
            checkChildren(e);
            Perturbation p;
            p.line = e->GetLineNum();
            p.name =
                uniqueName(e, perturbationIndex_, static_cast<int>(model_.perturbations.size()));
            const auto type = typeAttribute(e, "perturbation");
            if (!type) continue;
            p.type = *type == "Force"    ? PerturbationType::Force
                     : *type == "Moment" ? PerturbationType::Moment
                                         : PerturbationType::Motion;
            bool ok = p.type == PerturbationType::Motion ? perturbedDof(e, p) : load(e, p);
            ok = shapes(e, p) && ok;
            if (ok) model_.perturbations.push_back(std::move(p));
        }
    }

    // A Force's or Moment's body, frame, direction, point and EqWrench.
    bool load(const XMLElement* e, Perturbation& p) {
        const bool force = p.type == PerturbationType::Force;
        const char* what = force ? "Force" : "Moment";
        if (const XMLElement* d = single(e, "DegreeOfFreedom"))
            warning(d,
                    where(d) + ": a " + what + " moves no DOF (that is Type=\"Motion\"); ignored");
        bool ok = true;
        int frame = -2;  // -2: not given
        if (const char* parent = io::attribute(e, "Parent")) {
            frame = parentBody(e, parent);
            ok = frame != -2;
        }
        const XMLElement* point = single(e, "ApplicationPoint");
        int body = frame;
        if (point) {
            if (!vector3(point, p.point)) ok = false;
            if (const char* parent = io::attribute(point, "Parent")) {
                body = parentBody(point, parent);
                if (body == -2) ok = false;
            }
            if (!force)
                warning(point, where(point) +
                                   ": a Moment has no point of application; only its "
                                   "Parent (the body it turns) is read");
        } else if (force) {
            error(e, where(e) +
                         ": a Force needs an <ApplicationPoint Parent=\"BODY\">x y z"
                         "</ApplicationPoint> saying where it acts");
            ok = false;
        }
        if (ok && body == kGround) {
            error(point ? point : e,
                  where(point ? point : e) + ": a " + what +
                      " must act on a body, not ground; name the body in the Parent of " +
                      (point ? "<ApplicationPoint>" : "<Perturbation>"));
            ok = false;
        }
        if (ok && body == -2) {
            error(e, where(e) + ": name the body the " + what +
                         " acts on in the Perturbation's Parent attribute" +
                         (force ? " or the ApplicationPoint's" : ""));
            ok = false;
        }
        p.body = body;
        p.frame = frame == -2 ? body : frame;
        if (const XMLElement* d = single(e, "ApplicationDirection")) {
            if (vector3(d, p.direction)) {
                if (!(p.direction.norm() > 1e-12)) {
                    error(d, where(d) + ": the direction must not be zero");
                    ok = false;
                } else {
                    p.direction.normalize();
                }
            } else {
                ok = false;
            }
        } else {
            error(e, where(e) + ": a " + what +
                         " needs an <ApplicationDirection>x y z</ApplicationDirection> (in the "
                         "Parent frame)");
            ok = false;
        }
        if (const XMLElement* w = single(e, "EqWrench"))
            if (!vector3(w, p.eqWrench)) ok = false;
        return ok;
    }

    // A Motion's DOF: named, and locked (an unlocked DOF is moved by the dynamics).
    bool perturbedDof(const XMLElement* e, Perturbation& p) {
        for (const char* tag : {"ApplicationDirection", "ApplicationPoint", "EqWrench"})
            if (const XMLElement* c = single(e, tag))
                warning(c, where(c) + ": a Motion prescribes a DOF's position; <" + tag +
                               "> has no meaning for it and is ignored");
        const XMLElement* d = single(e, "DegreeOfFreedom");
        if (!d) {
            error(e, where(e) +
                         ": a Motion needs <DegreeOfFreedom>NAME</DegreeOfFreedom>, the "
                         "locked DOF it moves");
            return false;
        }
        const std::string name = trimmed(io::textOf(d));
        const auto ref = model_.findDof(name);
        const auto order = model_.dofOrder();
        if (!ref) {
            std::vector<std::string> names;
            for (const auto& r : order) names.push_back(model_.dof(r).name);
            error(d, referenceMessage(d, "degree of freedom", name, names));
            return false;
        }
        if (!model_.dof(*ref).locked) {
            error(d, where(d) + ": '" + model_.dof(*ref).name +
                         "' is not Locked; a Motion moves a locked DOF (a platform), while an "
                         "unlocked one moves by the dynamics: lock it, or push it with a Force "
                         "or Moment");
            return false;
        }
        for (int i = 0; i < static_cast<int>(order.size()); ++i)
            if (order[i].body == ref->body && order[i].dof == ref->dof) p.dof = i;
        for (const auto& q : model_.perturbations)
            if (q.type == PerturbationType::Motion && q.dof == p.dof) {
                error(d, where(d) + ": '" + model_.dof(*ref).name +
                             "' is already moved by the Motion '" + q.name + "' (line " +
                             std::to_string(q.line) +
                             "); one Motion per DOF, with several "
                             "rows or ShapeParameters if its motion is a sum");
                return false;
            }
        return true;
    }

    // Every <ShapeParameters>: its type (Type, or the original's Parent), its rows, and each
    // row's own sense.
    bool shapes(const XMLElement* e, Perturbation& p) {
        static const std::vector<std::string_view> kinds{"SquarePulse", "GaussianPulse", "SineWave",
                                                         "RampAndHold"};
        bool ok = true;
        for (auto* sp : io::children(e, "ShapeParameters")) {
            PerturbationShape shape;
            shape.line = sp->GetLineNum();
            const char* type = io::attribute(sp, "Type");
            if (!type) type = io::attribute(sp, "Parent");
            const std::string expected =
                "SquarePulse, GaussianPulse, SineWave, RampAndHold or "
                "the name of a spline in <Functions>";
            if (!type) {
                error(sp, where(sp) + ": missing Type attribute (expected " + expected + ")");
                ok = false;
                continue;
            }
            std::vector<std::string> names(kinds.begin(), kinds.end());
            size_t k = 0;
            while (k < kinds.size() && !equalsIgnoreCase(std::string(kinds[k]), type)) ++k;
            if (k < kinds.size()) {
                shape.type = static_cast<ShapeType>(k);
            } else if (const int spline = splineIndex_.find(type); spline >= 0) {
                shape.type = ShapeType::Spline;
                shape.spline = spline;
                shape.curve = model_.splines[spline].curve;
            } else {
                for (const auto& sl : model_.splines) names.push_back(sl.name);
                std::string msg = where(sp) + ": unknown shape '" + shorten(type) + "' (expected " +
                                  expected + ")";
                if (const std::string hint = closestName(type, names); !hint.empty())
                    msg += "; did you mean '" + hint + "'?";
                error(sp, msg);
                ok = false;
                continue;
            }
            std::vector<double> v;
            if (!numbers(sp, v)) {
                ok = false;
                continue;
            }
            for (size_t i = 0; i + 2 < v.size(); i += 3)
                shape.rows.push_back({v[i], v[i + 1], v[i + 2]});
            if (shape.rows.empty() && shape.type == ShapeType::Spline)
                shape.rows.push_back({0, 1, 1});
            if (shape.rows.empty()) {
                error(sp, where(sp) + ": no rows; give rows of three numbers (" +
                              rowMeaning(shape.type) + ")");
                ok = false;
                continue;
            }
            if (!checkRows(sp, shape)) ok = false;
            if (p.type == PerturbationType::Motion && shape.type == ShapeType::SquarePulse) {
                error(sp, where(sp) +
                              ": a SquarePulse jumps, so a DOF moved by it would need an "
                              "infinite acceleration; move it with RampAndHold, "
                              "GaussianPulse, SineWave or a spline");
                ok = false;
            }
            p.shapes.push_back(std::move(shape));
        }
        if (ok && p.shapes.empty()) {
            error(e, where(e) + ": a perturbation needs a <ShapeParameters Type=\"...\"> (" +
                         "SquarePulse, GaussianPulse, SineWave, RampAndHold or a spline's name)");
            ok = false;
        }
        return ok;
    }

    static std::string rowMeaning(ShapeType t) {
        switch (t) {
            case ShapeType::SquarePulse: return "start s, duration s, amplitude";
            case ShapeType::GaussianPulse: return "centre s, standard deviation s, amplitude";
            case ShapeType::SineWave: return "frequency Hz, phase rad, amplitude";
            case ShapeType::RampAndHold: return "start s, duration s, distance";
            case ShapeType::Spline: return "delay s, time scale, gain";
        }
        return "";
    }

    // The second number of a row is a duration, a deviation, a phase or a time scale.
    bool checkRows(const XMLElement* sp, const PerturbationShape& shape) {
        for (size_t r = 0; r < shape.rows.size(); ++r) {
            const auto& [a, b, c] = shape.rows[r];
            (void)c;
            std::string bad;
            switch (shape.type) {
                case ShapeType::SquarePulse:
                    if (!(b >= 0)) bad = "the duration must be >= 0 s, got " + formatValue(b);
                    break;
                case ShapeType::GaussianPulse:
                    if (!(b >= 1e-6))  // narrower: its acceleration overflows
                        bad = "the standard deviation must be >= 1e-6 s, got " + formatValue(b);
                    break;
                case ShapeType::SineWave:
                    if (!(a >= 0 && a <= 1e4))
                        bad = "the frequency must be between 0 and 1e4 Hz, got " + formatValue(a);
                    break;
                case ShapeType::RampAndHold:
                    if (!(b >= 1e-6)) bad = "the duration must be >= 1e-6 s, got " + formatValue(b);
                    break;
                case ShapeType::Spline:
                    if (!(b >= 1e-6)) bad = "the time scale must be >= 1e-6, got " + formatValue(b);
                    break;
            }
            if (!bad.empty()) {
                error(sp, where(sp) + ": row " + std::to_string(r + 1) + " (" +
                              rowMeaning(shape.type) + "): " + bad);
                return false;
            }
        }
        return true;
    }

    // Feedback paths name DOFs, muscles and neurons: resolved once all are read. Then the
    // neurons must not read each other at the same instant in a loop (no output could be
    // computed first).
    void resolveFeedback() {
        for (auto& [neuron, element, synapse] : pendingFeedback_) {
            std::string why;
            const auto source = resolveFeedbackPath(model_, synapse.path, &why);
            if (!source) {
                error(element, where(element) + ": " + why);
                continue;
            }
            synapse.source = *source;
            model_.neurons[neuron].feedback.push_back(synapse);
        }
        std::vector<int> loop;
        if (!model_.neurons.empty() && neuronEvaluationOrder(model_, &loop).empty()) {
            std::string names;
            for (int n : loop) names += model_.neurons[n].name + " -> ";
            names += model_.neurons[loop.front()].name;
            // Reported at the first synapse of the loop.
            int line = model_.neurons[loop.front()].line;
            const int next = loop.size() > 1 ? loop[1] : loop[0];
            for (const auto& s : model_.neurons[loop.front()].feedback)
                if (instantNeuronInput(model_, s) == next) line = s.line;
            error(line, "the neurons " + names +
                            " read each other with no delay, so no output can be computed "
                            "first; give one of these synapses a delay > 0, or the neuron "
                            "whose muscle's activation or force is read an "
                            "ActivationTimeConstant");
        }
    }

    void compileFunctions(const XMLElement* section) {
        checkChildren(section);
        for (auto* e : io::children(section, "Spline")) {
            checkChildren(e);
            Spline s;
            s.line = e->GetLineNum();
            s.name = uniqueName(e, splineIndex_, static_cast<int>(model_.splines.size()));
            if (!typeAttribute(e, "spline")) continue;
            double a = 0, b = 0;
            bool ok = optionalScalar(e, "ConstraintA", a);
            ok = optionalScalar(e, "ConstraintB", b) && ok;
            const XMLElement* cp = single(e, "ControlPoints");
            std::vector<double> v;
            if (!cp || !numbers(cp, v) || !ok) continue;
            std::vector<double> x, y;
            for (size_t i = 0; i < v.size(); i += 2) {
                x.push_back(v[i]);
                y.push_back(v[i + 1]);
            }
            if (x.size() < 2) {
                error(cp, where(cp) + ": a spline needs at least 2 control points, found " +
                              std::to_string(x.size()));
                continue;
            }
            bool increasing = true;
            for (size_t i = 1; i < x.size() && increasing; ++i)
                if (!(x[i] > x[i - 1])) {
                    error(cp, where(cp) + ": x must be strictly increasing, but point " +
                                  std::to_string(i + 1) + " (x = " + formatValue(x[i]) +
                                  ") does not exceed point " + std::to_string(i) +
                                  " (x = " + formatValue(x[i - 1]) + ")");
                    increasing = false;
                }
            if (!increasing) continue;
            s.curve = NaturalCubicSpline(std::move(x), std::move(y), a, b);
            model_.splines.push_back(std::move(s));
        }
    }

    void compileParameters(const XMLElement* section) {
        checkChildren(section);
        Parameters& p = model_.parameters;
        if (const XMLElement* e = single(section, "EquilibrationType"))
            if (auto t = choice(e)) p.equilibrationType = *parseEquilibrationType(std::string(*t));
        optionalScalar(section, "MuscleSpecificTension", p.muscleSpecificTension);
        const bool duration = optionalScalar(section, "SimulationDuration", p.simulationDuration);
        optionalScalar(section, "IntegratorAccuracy", p.integratorAccuracy);
        const bool interval = optionalScalar(section, "OutputInterval", p.outputInterval);
        if (const XMLElement* e = single(section, "Integrator")) {
            // A file saved when the integrator was offered still loads, and runs the default.
            const std::string retired = retiredIntegratorReason(trimmed(io::textOf(e)));
            if (!retired.empty())
                warning(e, where(e) + ": " + retired + "; this model runs " +
                               integratorNames().front() + " (choose one of " + integratorList() +
                               ")");
            else if (auto t = choice(e)) p.integrator = std::string(*t);
        }
        // A run records duration / interval + 1 samples: refuse what no memory holds.
        const double samples = p.simulationDuration / p.outputInterval + 1;
        if (duration && interval && samples > kMaxSamples) {
            const XMLElement* e = single(section, "SimulationDuration");
            error(e ? e : section,
                  where(e ? e : section) + ": SimulationDuration / OutputInterval asks for " +
                      formatValue(std::round(samples)) + " samples, more than the " +
                      std::to_string(static_cast<long long>(kMaxSamples)) +
                      " a run may record; lengthen OutputInterval "
                      "or shorten SimulationDuration");
        }
    }

    void compileEnvironment(const XMLElement* section) {
        checkChildren(section);
        if (const XMLElement* g = single(section, "Gravity")) vector3(g, model_.gravity);
    }

    // Bodies are read first, parents resolved after (a parent may follow its child).
    void collectBodies(const XMLElement* section) {
        checkChildren(section);
        for (auto* e : io::children(section, "RigidBody")) {
            checkChildren(e);
            RigidBody b;
            b.line = e->GetLineNum();
            b.name = uniqueName(e, bodyIndex_, static_cast<int>(model_.bodies.size()));
            if (equalsIgnoreCase(b.name, "ground"))
                error(e, "'ground' is reserved for the fixed world frame; rename this body");
            std::string parent = "ground";
            const XMLElement* parentElement = e;
            if (const XMLElement* fl = single(e, "FrameLocation")) {
                vector3(fl, b.frameLocation);
                if (const char* p = io::attribute(fl, "Parent")) parent = p;
                parentElement = fl;
            }
            if (const XMLElement* m = single(e, "Mass")) scalar(m, b.mass);
            if (const XMLElement* c = single(e, "CenterOfMass")) vector3(c, b.centerOfMass);
            if (const XMLElement* in = single(e, "Inertia")) {
                std::vector<double> v;
                if (numbers(in, v)) {
                    for (int i = 0; i < 6; ++i) b.inertia[i] = v[i];
                    checkInertia(in, b);
                }
            }
            for (auto* d : io::children(e, "DegreeOfFreedom")) compileDof(d, b);
            if (b.dofs.size() > 6)
                error(e, where(e) + ": a body has at most 6 degrees of freedom, found " +
                             std::to_string(b.dofs.size()));
            parents_.push_back({parent, parentElement});
            model_.bodies.push_back(std::move(b));
        }
    }

    void checkInertia(const XMLElement* e, const RigidBody& b) {
        const Eigen::Matrix3d I = b.inertiaMatrix();
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
        const Eigen::Vector3d p = es.eigenvalues();
        const double tol = 1e-9 * std::max(1.0, p.cwiseAbs().maxCoeff());
        if (p.minCoeff() < -tol) {
            error(e, where(e) + ": the inertia is not positive semi-definite (principal moments " +
                         formatValue(p[0]) + ", " + formatValue(p[1]) + ", " + formatValue(p[2]) + ")");
            return;
        }
        // Principal moments of a real body obey the triangle inequality.
        if (p[0] + p[1] < p[2] - tol)
            error(e, where(e) + ": the principal moments " + formatValue(p[0]) + ", " +
                         formatValue(p[1]) + ", " + formatValue(p[2]) +
                         " violate the triangle inequality (no real body has them)");
    }

    void compileDof(const XMLElement* e, RigidBody& b) {
        checkChildren(e);
        DegreeOfFreedom d;
        d.line = e->GetLineNum();
        d.name = uniqueName(e, dofIndex_, 0);
        if (auto type = typeAttribute(e, "DegreeOfFreedom"))
            d.type = *type == "Translation" ? DofType::Translation : DofType::Rotation;
        if (const XMLElement* a = single(e, "Axis")) {
            if (vector3(a, d.axis)) {
                if (d.axis.norm() < 1e-12)
                    error(a, where(a) + ": the axis must not be zero");
                else
                    d.axis.normalize();
            }
        }
        if (const XMLElement* s = single(e, "State")) {
            std::vector<double> v;
            if (numbers(s, v)) {
                d.position = v[0];
                d.velocity = v[1];
            }
        }
        if (const XMLElement* l = single(e, "Locked")) boolean(l, d.locked);
        NameIndex postureNames("posture");
        for (auto* p : io::children(e, "Posture")) {
            Posture posture;
            posture.name = uniqueName(p, postureNames, 0);
            std::vector<double> v;
            if (numbers(p, v)) {
                posture.position = v[0];
                posture.velocity = v[1];
            }
            d.postures.push_back(posture);
        }
        b.dofs.push_back(std::move(d));
    }

    void resolveBodies() {
        const int n = static_cast<int>(model_.bodies.size());
        for (int i = 0; i < n; ++i) {
            const auto& [parent, element] = parents_[i];
            const int p = parentBody(element, parent);
            if (p == -2 || p == kGround) continue;
            if (p == i) {
                error(element, where(element) + ": body '" + model_.bodies[i].name +
                                   "' names itself as its parent");
                continue;
            }
            model_.bodies[i].parent = p;
        }
        // A cycle: walking up from some body never reaches ground. Each body is walked over
        // once (state: 0 unvisited, 1 on the current walk, 2 known to reach ground or a
        // reported cycle), so this is linear in the number of bodies.
        std::vector<char> state(n, 0);
        std::vector<int> walk;
        for (int i = 0; i < n; ++i) {
            walk.clear();
            int b = i;
            while (b != kGround && state[b] == 0) {
                state[b] = 1;
                walk.push_back(b);
                b = model_.bodies[b].parent;
            }
            if (b != kGround && state[b] == 1) reportCycle(b);
            for (int w : walk) state[w] = 2;
        }
    }

    // b lies on a cycle of parents: report it once, at its lowest-numbered body, and break
    // it so later stages (muscle paths, the topological order) never loop.
    void reportCycle(int b) {
        std::vector<int> cycle;
        int c = b;
        do {
            cycle.push_back(c);
            c = model_.bodies[c].parent;
        } while (c != b);
        std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
        std::string path;
        const size_t shown = std::min<size_t>(cycle.size(), 8);
        for (size_t k = 0; k < shown; ++k) path += model_.bodies[cycle[k]].name + " -> ";
        if (shown < cycle.size())
            path += "... (" + std::to_string(cycle.size() - shown) + " more) -> ";
        path += model_.bodies[cycle.front()].name;
        error(parents_[cycle.front()].second, "the body tree has a cycle (" + path +
                                                  "); every chain of Parent "
                                                  "bodies must end at ground");
        for (int k : cycle) model_.bodies[k].parent = kGround;
    }

    void compileNeurons(const XMLElement* section) {
        checkChildren(section);
        for (auto* e : io::children(section, "Neuron")) {
            checkChildren(e);
            Neuron n;
            n.line = e->GetLineNum();
            n.name = uniqueName(e, neuronIndex_, static_cast<int>(model_.neurons.size()));
            optionalScalar(e, "EqCCost", n.eqCCost);
            if (const XMLElement* q = single(e, "EqQCost")) {
                double v = 0;
                if (scalar(q, v)) n.eqQCost = v;
            }
            bounds(e, "EqBounds", n.eqLower, n.eqUpper);
            bounds(e, "OutputBounds", n.outputLower, n.outputUpper);
            if (const XMLElement* t = single(e, "ActivationTimeConstant")) {
                double v = 0;
                if (scalar(t, v)) n.activationTimeConstant = v;
            }
            for (auto* s : io::children(e, "Synapse")) {
                const char* type = io::attribute(s, "Type");
                const AttributeSpec* spec = specOf(s).attribute("Type");
                const auto kind = type ? matchChoice(*spec, type) : std::nullopt;
                if (!kind) {
                    warning(s, where(s) + ": unknown synapse Type '" + shorten(type ? type : "") +
                                   "' (Sinew simulates " + listChoices(spec->choices) +
                                   "); kept in the file, it contributes 0");
                    continue;
                }
                std::vector<double> v;
                if (!numbers(s, v)) continue;
                if (*kind == "treevalue") {
                    const std::string path = io::nameOf(s);
                    if (path.empty()) {
                        error(s, where(s) +
                                     ": a treevalue synapse names what it reads in its "
                                     "Name attribute, e.g. Name=\"dof:link1rz.position\"");
                        continue;
                    }
                    pendingFeedback_.push_back(
                        {static_cast<int>(model_.neurons.size()), s,
                         FeedbackSynapse{path, {}, v[0], v[1], s->GetLineNum()}});
                    continue;
                }
                if (v.empty()) {
                    error(s, where(s) + ": a constant synapse needs a value");
                } else if (n.hasConstantSynapse) {
                    warning(s,
                            where(s) + ": more than one constant synapse; their values are added");
                    n.synapse += v[0];
                } else {
                    n.synapse = v[0];
                    n.hasConstantSynapse = true;
                }
            }
            model_.neurons.push_back(std::move(n));
        }
    }

    void bounds(const XMLElement* parent, const char* tag, double& lo, double& hi) {
        const XMLElement* e = single(parent, tag);
        if (!e) return;
        std::vector<double> v;
        if (!numbers(e, v)) return;
        if (v[0] > v[1]) {
            error(e, where(e) + ": the lower bound " + formatValue(v[0]) +
                         " exceeds the upper bound " + formatValue(v[1]));
            return;
        }
        lo = v[0];
        hi = v[1];
    }

    void compileMuscles(const XMLElement* section) {
        checkChildren(section);
        std::vector<std::string> muscleOfNeuron(model_.neurons.size());
        for (auto* e : io::children(section, "Muscle")) {
            checkChildren(e);
            Muscle m;
            m.line = e->GetLineNum();
            m.name = uniqueName(e, muscleIndex_, static_cast<int>(model_.muscles.size()));
            // MotorNeuron: text, or a Name attribute.
            if (const XMLElement* mn = single(e, "MotorNeuron")) {
                std::string name = trimmed(io::textOf(mn));
                if (name.empty()) name = io::nameOf(mn);
                if (name.empty()) {
                    error(mn, where(mn) + ": <MotorNeuron> names no neuron");
                } else {
                    m.neuron = neuronIndex_.find(name);
                    if (m.neuron < 0) {
                        error(mn,
                              referenceMessage(mn, "MotorNeuron", name, namesOf(model_.neurons)));
                    } else if (!muscleOfNeuron[m.neuron].empty()) {
                        error(mn, where(mn) + ": neuron '" + name + "' already drives muscle '" +
                                      muscleOfNeuron[m.neuron] +
                                      "'; each muscle needs its own motor neuron");
                    } else {
                        muscleOfNeuron[m.neuron] = m.name;
                    }
                }
            }
            requiredScalar(e, "MaxForce", m.params.maxForce);
            const XMLElement* mod = single(e, "Model");
            if (!mod || !typeAttribute(mod, "muscle Model")) continue;
            compileZajac(mod, m);
            model_.muscles.push_back(std::move(m));
        }
    }

    void compileZajac(const XMLElement* mod, Muscle& m) {
        checkChildren(mod);
        ZajacParameters& p = m.params;
        requiredScalar(mod, "TendonSlackLength", p.tendonSlackLength);
        requiredScalar(mod, "OptimalFiberLength", p.optimalFiberLength);
        optionalScalar(mod, "PennationAngle", p.pennationAngle);
        optionalScalar(mod, "PassiveDamping", p.passiveDamping);
        requiredScalar(mod, "Timescale", p.timescale);

        if (const XMLElement* refs = single(mod, "FunctionReferences")) {
            checkChildren(refs);
            m.activeForceLength = splineReference(refs, "ActiveForceLength");
            m.passiveForceLength = splineReference(refs, "PassiveForceLength");
            m.forceVelocity = splineReference(refs, "ActiveForceVelocity");
        }

        const XMLElement* path = single(mod, "MusclePath");
        if (!path) return;
        checkChildren(path);
        for (auto* pt : io::children(path, "Point")) {
            PathPoint point;
            point.line = pt->GetLineNum();
            const char* parent = io::attribute(pt, "Parent");
            if (!parent) {
                error(pt, where(pt) + ": a path point needs a Parent body");
            } else {
                point.body = parentBody(pt, parent);
            }
            vector3(pt, point.location);
            m.path.push_back(point);
        }
        if (m.path.size() < 2)
            error(path, where(path) + ": a muscle path needs at least 2 points, found " +
                            std::to_string(m.path.size()));
    }

    int splineReference(const XMLElement* refs, const char* tag) {
        const XMLElement* e = single(refs, tag);
        if (!e) return -1;
        const std::string name = trimmed(io::textOf(e));
        const int s = splineIndex_.find(name);
        if (s < 0) error(e, referenceMessage(e, "spline", name, namesOf(model_.splines)));
        return s;
    }

    const io::Document& doc_;
    std::string file_;
    Diagnostics diags_;
    Model model_;
    std::vector<std::pair<std::string, const XMLElement*>> parents_;
    struct PendingFeedback {
        int neuron;
        const XMLElement* element;
        FeedbackSynapse synapse;
    };
    std::vector<PendingFeedback> pendingFeedback_;
    NameIndex bodyIndex_{"body"}, dofIndex_{"degree of freedom"}, splineIndex_{"spline"},
        muscleIndex_{"muscle"}, neuronIndex_{"neuron"}, perturbationIndex_{"perturbation"};
};

}  // namespace

CompileResult compile(const io::Document& doc) { return Compiler(doc).run(); }

LoadedModel loadModel(const std::string& path) {
    LoadedModel out;
    auto doc = std::make_unique<io::Document>();
    io::LoadError err;
    if (!doc->loadFile(path, &err)) {
        out.compiled.diagnostics.error(path, err.line, err.message);
        return out;
    }
    out.compiled = compile(*doc);
    out.document = std::move(doc);
    return out;
}

}  // namespace sinew::model
