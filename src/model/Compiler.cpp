#include "sinew/model/Compiler.h"
#include "sinew/model/ClosestName.h"

#include "sinew/io/Document.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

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
        if (ec != std::errc() || ptr != token.c_str() + token.size()) {
            bad = token;
            return false;
        }
        if (!std::isfinite(v)) {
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

    void unknown(const XMLElement* e, const char* what = nullptr) {
        std::string msg = std::string("unknown element <") + e->Name() + "> in " +
                          where(e->Parent()->ToElement());
        if (what) msg += std::string(" (") + what + ")";
        msg += "; kept in the file, ignored by Sinew";
        warning(e, msg);
    }

    // Warns once for every child of e whose tag is not in known.
    void checkChildren(const XMLElement* e, std::initializer_list<const char*> known) {
        for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
            bool ok = false;
            for (const char* k : known) ok = ok || equalsIgnoreCase(c->Name(), k);
            if (!ok) unknown(c);
        }
    }

    // Element e must appear at most once in its parent; warn for repeats.
    const XMLElement* single(const XMLElement* parent, const char* tag) {
        auto list = io::children(parent, tag);
        if (list.size() > 1)
            for (size_t i = 1; i < list.size(); ++i)
                warning(list[i], std::string("<") + list[i]->Name() + "> given more than once in " +
                                     where(parent) + "; the first one is used");
        return list.empty() ? nullptr : list.front();
    }

    // ---- values ------------------------------------------------------------------------
    bool numbers(const XMLElement* e, size_t count, std::vector<double>& out) {
        std::string bad;
        if (!parseNumbers(io::textOf(e), out, bad)) {
            error(e, where(e) + ": '" + shorten(bad) + "' is not a finite number");
            return false;
        }
        if (count && out.size() != count) {
            error(e, where(e) + ": expected " + std::to_string(count) + " numbers, found " +
                         std::to_string(out.size()));
            return false;
        }
        return true;
    }
    bool scalar(const XMLElement* e, double& out) {
        std::vector<double> v;
        if (!numbers(e, 1, v)) return false;
        out = v[0];
        return true;
    }
    bool vector3(const XMLElement* e, Eigen::Vector3d& out) {
        std::vector<double> v;
        if (!numbers(e, 3, v)) return false;
        out = Eigen::Vector3d(v[0], v[1], v[2]);
        return true;
    }
    bool boolean(const XMLElement* e, bool& out) {
        std::string t = io::toLower(io::textOf(e));
        t.erase(0, t.find_first_not_of(" \t\r\n"));
        t.erase(t.find_last_not_of(" \t\r\n") + 1);
        if (t == "true" || t == "1") out = true;
        else if (t == "false" || t == "0") out = false;
        else {
            error(e, where(e) + ": '" + shorten(t) + "' is not a boolean (true or false)");
            return false;
        }
        return true;
    }
    std::string trimmedText(const XMLElement* e) {
        std::string t = io::textOf(e);
        t.erase(0, t.find_first_not_of(" \t\r\n"));
        t.erase(t.find_last_not_of(" \t\r\n") + 1);
        return t;
    }
    // Required positive (or non-negative) scalar child.
    bool requiredScalar(const XMLElement* parent, const char* tag, double& out) {
        const XMLElement* e = single(parent, tag);
        if (!e) {
            error(parent, where(parent) + ": missing required element <" + tag + ">");
            return false;
        }
        return scalar(e, out);
    }
    bool optionalScalar(const XMLElement* parent, const char* tag, double& out) {
        const XMLElement* e = single(parent, tag);
        return !e || scalar(e, out);
    }
    void mustBe(bool condition, const XMLElement* parent, const char* tag,
                const std::string& rule, double value) {
        if (condition) return;
        const XMLElement* e = io::firstChild(parent, tag);
        error(e ? e : parent, where(e ? e : parent) + ": " + tag + " must be " + rule +
                                  ", got " + formatValue(value));
    }
    static std::string formatValue(double v) {
        char buf[64];
        auto r = std::to_chars(buf, buf + sizeof buf, v);
        return std::string(buf, r.ptr);
    }

    // Name attribute, required and unique within its kind (case-insensitive).
    std::string uniqueName(const XMLElement* e, const char* kind,
                           std::map<std::string, int>& seen) {
        std::string name = io::nameOf(e);
        if (name.empty()) {
            error(e, where(e) + ": " + kind + " has no Name attribute");
            return name;
        }
        auto [it, inserted] = seen.emplace(io::toLower(name), e->GetLineNum());
        if (!inserted)
            error(e, std::string("duplicate ") + kind + " name '" + name +
                         "' (names are case-insensitive; first defined on line " +
                         std::to_string(it->second) + ")");
        return name;
    }

    // ---- sections ----------------------------------------------------------------------
    void compileRoot(const XMLElement* root) {
        model_.file = file_;
        for (auto* c = root->FirstChildElement(); c; c = c->NextSiblingElement()) {
            const char* n = c->Name();
            static const char* known[] = {"Functions", "View",      "Parameters",
                                          "Bodies",    "Resources", "Environment",
                                          "Muscles",   "Neurons",   "FeasibleForces",
                                          "Internal",  "Dynamic"};
            bool ok = false;
            for (const char* k : known) ok = ok || equalsIgnoreCase(n, k);
            if (!ok) unknown(c);
        }
        // Order matters for references: splines and bodies before muscles, neurons first.
        for (auto* s : io::children(root, "Functions")) compileFunctions(s);
        for (auto* s : io::children(root, "Parameters")) compileParameters(s);
        for (auto* s : io::children(root, "Environment")) compileEnvironment(s);
        for (auto* s : io::children(root, "Bodies")) collectBodies(s);
        resolveBodies();
        for (auto* s : io::children(root, "Neurons")) compileNeurons(s);
        for (auto* s : io::children(root, "Muscles")) compileMuscles(s);
        for (auto* s : io::children(root, "FeasibleForces"))
            warning(s, "<FeasibleForces> is not supported yet; kept in the file, ignored");
    }

    void compileFunctions(const XMLElement* section) {
        for (auto* e = section->FirstChildElement(); e; e = e->NextSiblingElement()) {
            if (!equalsIgnoreCase(e->Name(), "Spline")) {
                unknown(e);
                continue;
            }
            Spline s;
            s.line = e->GetLineNum();
            s.name = uniqueName(e, "spline", splineNames_);
            checkChildren(e, {"ConstraintA", "ConstraintB", "ControlPoints"});
            const char* type = io::attribute(e, "Type");
            if (!type) {
                error(e, where(e) + ": missing Type attribute (expected NaturalCubic)");
                continue;
            }
            if (!equalsIgnoreCase(type, "NaturalCubic")) {
                error(e, where(e) + ": unknown spline Type '" + type + "' (supported: NaturalCubic)");
                continue;
            }
            double a = 0, b = 0;
            bool ok = optionalScalar(e, "ConstraintA", a);
            ok = optionalScalar(e, "ConstraintB", b) && ok;
            const XMLElement* cp = single(e, "ControlPoints");
            if (!cp) {
                error(e, where(e) + ": missing required element <ControlPoints>");
                continue;
            }
            std::vector<double> v;
            if (!numbers(cp, 0, v) || !ok) continue;
            if (v.size() % 2 != 0) {
                error(cp, where(cp) + ": control points come in x y pairs, found " +
                              std::to_string(v.size()) + " numbers");
                continue;
            }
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
        Parameters& p = model_.parameters;
        for (auto* e = section->FirstChildElement(); e; e = e->NextSiblingElement()) {
            const char* n = e->Name();
            if (equalsIgnoreCase(n, "EquilibrationType")) {
                const std::string t = trimmedText(e);
                if (equalsIgnoreCase(t, "MinimumActivation"))
                    p.equilibrationType = EquilibrationType::MinimumActivation;
                else if (equalsIgnoreCase(t, "MinimumForce"))
                    p.equilibrationType = EquilibrationType::MinimumForce;
                else if (equalsIgnoreCase(t, "UserDefined"))
                    p.equilibrationType = EquilibrationType::UserDefined;
                else
                    error(e, where(e) + ": unknown EquilibrationType '" + shorten(t) +
                                 "' (expected MinimumActivation, MinimumForce or UserDefined)");
            } else if (equalsIgnoreCase(n, "MuscleSpecificTension")) {
                positive(e, p.muscleSpecificTension);
            } else if (equalsIgnoreCase(n, "SimulationDuration")) {
                positive(e, p.simulationDuration);
            } else if (equalsIgnoreCase(n, "IntegratorAccuracy")) {
                positive(e, p.integratorAccuracy);
            } else if (equalsIgnoreCase(n, "OutputInterval")) {
                positive(e, p.outputInterval);
            } else if (equalsIgnoreCase(n, "Integrator")) {
                const std::string t = trimmedText(e);
                const auto& names = integratorNames();
                if (std::string canonical = canonicalIntegratorName(t); !canonical.empty()) {
                    p.integrator = std::move(canonical);
                } else {
                    std::string msg = where(e) + ": unknown Integrator '" + shorten(t) + "' (expected ";
                    for (size_t i = 0; i < names.size(); ++i)
                        msg += (i ? (i + 1 == names.size() ? " or " : ", ") : "") + names[i];
                    msg += ")";
                    if (const std::string hint = closestName(t, names); !hint.empty())
                        msg += "; did you mean '" + hint + "'?";
                    error(e, msg);
                }
            } else {
                unknown(e);
            }
        }
    }
    void positive(const XMLElement* e, double& out) {
        double v = 0;
        if (!scalar(e, v)) return;
        if (!(v > 0)) {
            error(e, where(e) + ": must be > 0, got " + formatValue(v));
            return;
        }
        out = v;
    }

    void compileEnvironment(const XMLElement* section) {
        for (auto* e = section->FirstChildElement(); e; e = e->NextSiblingElement()) {
            if (equalsIgnoreCase(e->Name(), "Gravity")) vector3(e, model_.gravity);
            else if (equalsIgnoreCase(e->Name(), "Contacts") ||
                     equalsIgnoreCase(e->Name(), "Perturbations"))
                unknown(e, "not supported yet");
            else unknown(e);
        }
    }

    // Bodies are read first, parents resolved after (a parent may follow its child).
    void collectBodies(const XMLElement* section) {
        for (auto* e = section->FirstChildElement(); e; e = e->NextSiblingElement()) {
            if (!equalsIgnoreCase(e->Name(), "RigidBody")) {
                unknown(e);
                continue;
            }
            RigidBody b;
            b.line = e->GetLineNum();
            b.name = uniqueName(e, "body", bodyNames_);
            if (equalsIgnoreCase(b.name, "ground"))
                error(e, "'ground' is reserved for the fixed world frame; rename this body");
            checkChildren(e, {"FrameLocation", "DegreeOfFreedom", "Mass", "Inertia",
                              "CenterOfMass"});
            std::string parent = "ground";
            const XMLElement* parentElement = e;
            if (const XMLElement* fl = single(e, "FrameLocation")) {
                vector3(fl, b.frameLocation);
                if (const char* p = io::attribute(fl, "Parent")) parent = p;
                parentElement = fl;
            }
            if (const XMLElement* m = single(e, "Mass")) {
                if (scalar(m, b.mass) && !(b.mass > 0))
                    error(m, where(m) + ": Mass must be > 0, got " + formatValue(b.mass));
            } else {
                error(e, where(e) + ": missing required element <Mass>");
            }
            if (const XMLElement* c = single(e, "CenterOfMass")) vector3(c, b.centerOfMass);
            if (const XMLElement* in = single(e, "Inertia")) {
                std::vector<double> v;
                if (numbers(in, 6, v)) {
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
        DegreeOfFreedom d;
        d.line = e->GetLineNum();
        d.name = uniqueName(e, "degree of freedom", dofNames_);
        checkChildren(e, {"Axis", "State", "Locked", "Posture"});
        const char* type = io::attribute(e, "Type");
        if (!type) {
            error(e, where(e) + ": missing Type attribute (Translation or Rotation)");
        } else if (equalsIgnoreCase(type, "Translation")) {
            d.type = DofType::Translation;
        } else if (equalsIgnoreCase(type, "Rotation")) {
            d.type = DofType::Rotation;
        } else {
            error(e, where(e) + ": unknown DegreeOfFreedom Type '" + type +
                         "' (expected Translation or Rotation)");
        }
        if (const XMLElement* a = single(e, "Axis")) {
            if (vector3(a, d.axis)) {
                if (d.axis.norm() < 1e-12)
                    error(a, where(a) + ": the axis must not be zero");
                else
                    d.axis.normalize();
            }
        } else {
            error(e, where(e) + ": missing required element <Axis>");
        }
        if (const XMLElement* s = single(e, "State")) {
            std::vector<double> v;
            if (numbers(s, 2, v)) {
                d.position = v[0];
                d.velocity = v[1];
            }
        }
        if (const XMLElement* l = single(e, "Locked")) boolean(l, d.locked);
        std::map<std::string, int> postureNames;
        for (auto* p : io::children(e, "Posture")) {
            Posture posture;
            posture.name = uniqueName(p, "posture", postureNames);
            std::vector<double> v;
            if (numbers(p, 2, v)) {
                posture.position = v[0];
                posture.velocity = v[1];
            }
            d.postures.push_back(posture);
        }
        b.dofs.push_back(std::move(d));
    }

    void resolveBodies() {
        std::vector<std::string> names;
        for (const auto& b : model_.bodies) names.push_back(b.name);
        for (size_t i = 0; i < model_.bodies.size(); ++i) {
            const auto& [parent, element] = parents_[i];
            if (equalsIgnoreCase(parent, "ground")) continue;
            const int p = model_.findBody(parent);
            if (p < 0) {
                error(element, referenceMessage(element, "Parent body", parent, names));
                continue;
            }
            if (p == static_cast<int>(i)) {
                error(element, where(element) + ": body '" + model_.bodies[i].name +
                                   "' names itself as its parent");
                continue;
            }
            model_.bodies[i].parent = p;
        }
        // A cycle: walking up from some body never reaches ground.
        std::set<int> reported;
        for (size_t i = 0; i < model_.bodies.size(); ++i) {
            std::vector<int> chain;
            int b = static_cast<int>(i);
            while (b != kGround && std::find(chain.begin(), chain.end(), b) == chain.end()) {
                chain.push_back(b);
                b = model_.bodies[b].parent;
            }
            if (b == kGround) continue;
            // b is on the cycle; report it once.
            std::vector<int> cycle;
            int c = b;
            do {
                cycle.push_back(c);
                c = model_.bodies[c].parent;
            } while (c != b);
            const int first = *std::min_element(cycle.begin(), cycle.end());
            if (!reported.insert(first).second) continue;
            std::string path;
            for (int k : cycle) path += model_.bodies[k].name + " -> ";
            path += model_.bodies[cycle.front()].name;
            error(parents_[first].second,
                  "the body tree has a cycle (" + path + "); every chain of Parent "
                  "bodies must end at ground");
            // Break the cycle so later stages (muscle paths) never loop.
            for (int k : cycle) model_.bodies[k].parent = kGround;
        }
    }

    std::string referenceMessage(const XMLElement* e, const std::string& what,
                                 const std::string& name, const std::vector<std::string>& names) {
        std::string msg = where(e) + ": unknown " + what + " '" + name + "'";
        const std::string hint = closestName(name, names);
        if (!hint.empty()) msg += "; did you mean '" + hint + "'?";
        return msg;
    }

    void compileNeurons(const XMLElement* section) {
        for (auto* e = section->FirstChildElement(); e; e = e->NextSiblingElement()) {
            if (!equalsIgnoreCase(e->Name(), "Neuron")) {
                unknown(e);
                continue;
            }
            Neuron n;
            n.line = e->GetLineNum();
            n.name = uniqueName(e, "neuron", neuronNames_);
            checkChildren(e, {"EqCCost", "EqQCost", "EqBounds", "OutputBounds", "Synapse"});
            optionalScalar(e, "EqCCost", n.eqCCost);
            if (const XMLElement* q = single(e, "EqQCost")) {
                double v = 0;
                if (scalar(q, v)) n.eqQCost = v;
            }
            bounds(e, "EqBounds", n.eqLower, n.eqUpper);
            bounds(e, "OutputBounds", n.outputLower, n.outputUpper);
            for (auto* s : io::children(e, "Synapse")) {
                const char* type = io::attribute(s, "Type");
                if (type && equalsIgnoreCase(type, "constant")) {
                    std::vector<double> v;
                    if (numbers(s, 0, v)) {
                        if (v.empty()) {
                            error(s, where(s) + ": a constant synapse needs a value");
                        } else if (n.hasConstantSynapse) {
                            warning(s, where(s) + ": more than one constant synapse; their values are added");
                            n.synapse += v[0];
                        } else {
                            n.synapse = v[0];
                            n.hasConstantSynapse = true;
                        }
                    }
                } else {
                    warning(s, where(s) + ": synapse Type '" + (type ? type : "") +
                                   "' is not simulated yet (only constant); it contributes 0");
                }
            }
            model_.neurons.push_back(std::move(n));
        }
    }

    void bounds(const XMLElement* parent, const char* tag, double& lo, double& hi) {
        const XMLElement* e = single(parent, tag);
        if (!e) return;
        std::vector<double> v;
        if (!numbers(e, 2, v)) return;
        if (v[0] > v[1]) {
            error(e, where(e) + ": the lower bound " + formatValue(v[0]) +
                         " exceeds the upper bound " + formatValue(v[1]));
            return;
        }
        lo = v[0];
        hi = v[1];
    }

    void compileMuscles(const XMLElement* section) {
        std::vector<std::string> neuronNames, splineNames, bodyNames{"ground"};
        for (const auto& n : model_.neurons) neuronNames.push_back(n.name);
        for (const auto& s : model_.splines) splineNames.push_back(s.name);
        for (const auto& b : model_.bodies) bodyNames.push_back(b.name);
        std::map<int, std::string> neuronOwner;
        for (auto* e = section->FirstChildElement(); e; e = e->NextSiblingElement()) {
            if (!equalsIgnoreCase(e->Name(), "Muscle")) {
                unknown(e);
                continue;
            }
            Muscle m;
            m.line = e->GetLineNum();
            m.name = uniqueName(e, "muscle", muscleNames_);
            checkChildren(e, {"MotorNeuron", "MaxForce", "Model"});
            // MotorNeuron: text, or a Name attribute.
            if (const XMLElement* mn = single(e, "MotorNeuron")) {
                std::string name = trimmedText(mn);
                if (name.empty()) name = io::nameOf(mn);
                if (name.empty()) {
                    error(mn, where(mn) + ": <MotorNeuron> names no neuron");
                } else {
                    m.neuron = model_.findNeuron(name);
                    if (m.neuron < 0) {
                        error(mn, referenceMessage(mn, "MotorNeuron", name, neuronNames));
                    } else if (auto it = neuronOwner.find(m.neuron); it != neuronOwner.end()) {
                        error(mn, where(mn) + ": neuron '" + name + "' already drives muscle '" +
                                      it->second + "'; each muscle needs its own motor neuron");
                    } else {
                        neuronOwner[m.neuron] = m.name;
                    }
                }
            } else {
                error(e, where(e) + ": missing required element <MotorNeuron>");
            }
            if (requiredScalar(e, "MaxForce", m.params.maxForce))
                mustBe(m.params.maxForce >= 0, e, "MaxForce", ">= 0", m.params.maxForce);
            const XMLElement* mod = single(e, "Model");
            if (!mod) {
                error(e, where(e) + ": missing required element <Model Type=\"Zajac\">");
                continue;
            }
            const char* type = io::attribute(mod, "Type");
            if (!type || !equalsIgnoreCase(type, "Zajac")) {
                error(mod, where(mod) + ": unknown muscle Model Type '" + (type ? type : "") +
                               "' (supported: Zajac)");
                continue;
            }
            compileZajac(mod, m, splineNames, bodyNames);
            model_.muscles.push_back(std::move(m));
        }
    }

    void compileZajac(const XMLElement* mod, Muscle& m, const std::vector<std::string>& splineNames,
                      const std::vector<std::string>& bodyNames) {
        checkChildren(mod, {"TendonSlackLength", "OptimalFiberLength", "PennationAngle",
                            "PassiveDamping", "Timescale", "FunctionReferences", "MusclePath"});
        ZajacParameters& p = m.params;
        if (requiredScalar(mod, "TendonSlackLength", p.tendonSlackLength))
            mustBe(p.tendonSlackLength >= 0, mod, "TendonSlackLength", ">= 0", p.tendonSlackLength);
        if (requiredScalar(mod, "OptimalFiberLength", p.optimalFiberLength))
            mustBe(p.optimalFiberLength > 0, mod, "OptimalFiberLength", "> 0", p.optimalFiberLength);
        if (optionalScalar(mod, "PennationAngle", p.pennationAngle))
            mustBe(p.pennationAngle >= 0 && p.pennationAngle < std::numbers::pi / 2, mod,
                   "PennationAngle", "in [0, pi/2) radians", p.pennationAngle);
        if (optionalScalar(mod, "PassiveDamping", p.passiveDamping))
            mustBe(p.passiveDamping >= 0, mod, "PassiveDamping", ">= 0", p.passiveDamping);
        if (requiredScalar(mod, "Timescale", p.timescale))
            mustBe(p.timescale > 0, mod, "Timescale", "> 0", p.timescale);

        const XMLElement* refs = single(mod, "FunctionReferences");
        if (!refs) {
            error(mod, where(mod) + ": missing required element <FunctionReferences>");
        } else {
            checkChildren(refs, {"ActiveForceLength", "PassiveForceLength", "ActiveForceVelocity"});
            m.activeForceLength = splineReference(refs, "ActiveForceLength", splineNames);
            m.passiveForceLength = splineReference(refs, "PassiveForceLength", splineNames);
            m.forceVelocity = splineReference(refs, "ActiveForceVelocity", splineNames);
        }

        const XMLElement* path = single(mod, "MusclePath");
        if (!path) {
            error(mod, where(mod) + ": missing required element <MusclePath>");
            return;
        }
        checkChildren(path, {"Point"});
        for (auto* pt : io::children(path, "Point")) {
            PathPoint point;
            point.line = pt->GetLineNum();
            const char* parent = io::attribute(pt, "Parent");
            if (!parent) {
                error(pt, where(pt) + ": a path point needs a Parent body");
            } else if (equalsIgnoreCase(parent, "ground")) {
                point.body = kGround;
            } else {
                point.body = model_.findBody(parent);
                if (point.body < 0) error(pt, referenceMessage(pt, "Parent body", parent, bodyNames));
            }
            vector3(pt, point.location);
            m.path.push_back(point);
        }
        if (m.path.size() < 2)
            error(path, where(path) + ": a muscle path needs at least 2 points, found " +
                            std::to_string(m.path.size()));
    }

    int splineReference(const XMLElement* refs, const char* tag,
                        const std::vector<std::string>& splineNames) {
        const XMLElement* e = single(refs, tag);
        if (!e) {
            error(refs, where(refs) + ": missing required element <" + tag + ">");
            return -1;
        }
        const std::string name = trimmedText(e);
        const int s = model_.findSpline(name);
        if (s < 0) error(e, referenceMessage(e, "spline", name, splineNames));
        return s;
    }

    const io::Document& doc_;
    std::string file_;
    Diagnostics diags_;
    Model model_;
    std::vector<std::pair<std::string, const XMLElement*>> parents_;
    std::map<std::string, int> bodyNames_, dofNames_, splineNames_, muscleNames_, neuronNames_;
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
