#include "sinew/dynamics/Recording.h"

#include "sinew/io/AtomicFile.h"
#include "sinew/io/TextInput.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>

namespace sinew::dynamics {

namespace {

void appendNumber(std::string& out, double v) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
}

bool parseNumber(const std::string& token, double& v) {
    // from_chars does not take a leading '+', "inf" spelt differently, etc.: strtod does.
    if (token.empty()) return false;
    char* end = nullptr;
    v = std::strtod(token.c_str(), &end);
    return end == token.c_str() + token.size();
}

std::string trim(const std::string& s) {
    size_t a = 0, b = s.size();
    while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
    return s.substr(a, b - a);
}

std::vector<std::string> words(const std::string& text) {
    std::istringstream in(text);
    std::vector<std::string> out;
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

}  // namespace

int Recording::column(const std::string& name) const {
    for (size_t i = 0; i < columns.size(); ++i)
        if (io::equalsIgnoreCase(columns[i], name)) return static_cast<int>(i);
    return -1;
}

std::vector<std::string> recordingColumns(const model::Model& model) {
    std::vector<std::string> cols{"time"};
    const auto order = model.dofOrder();
    for (const auto& r : order) cols.push_back(model.dof(r).name);
    for (const auto& r : order) cols.push_back(model.dof(r).name + "_velocity");
    for (const auto& m : model.muscles) cols.push_back(m.name + "_force");
    for (const auto& m : model.muscles) cols.push_back(m.name + "_activation");
    for (const auto& n : model.neurons) cols.push_back(n.name + "_output");
    for (const auto& p : model.perturbations) cols.push_back(p.name + "_value");
    return cols;
}

const std::vector<std::string>& pushColumns() {
    static const std::vector<std::string> names{
        "mouse_push_value", "mouse_push_fx", "mouse_push_fy", "mouse_push_fz",
        "mouse_push_x",     "mouse_push_y",  "mouse_push_z"};
    return names;
}

Recording makeRecording(const model::Model& model, const std::vector<Sample>& samples) {
    Recording rec;
    rec.columns = recordingColumns(model);
    const size_t base = rec.columns.size();
    bool pushed = false;
    for (const Sample& s : samples) pushed = pushed || s.pushForce.squaredNorm() > 0;
    for (const std::string& c : pushColumns())  // a model's own name there: left out
        pushed = pushed && rec.column(c) < 0;
    if (pushed) rec.columns.insert(rec.columns.end(), pushColumns().begin(), pushColumns().end());
    for (const Sample& s : samples) {
        std::vector<double> row;
        row.reserve(rec.columns.size());
        row.push_back(s.time);
        for (const Eigen::VectorXd* v :
             {&s.positions, &s.velocities, &s.forces, &s.activations, &s.outputs, &s.perturbations})
            for (Eigen::Index i = 0; i < v->size(); ++i) row.push_back((*v)[i]);
        row.resize(base, 0.0);
        if (pushed) {
            row.push_back(s.pushForce.norm());
            for (int k = 0; k < 3; ++k) row.push_back(s.pushForce[k]);
            for (int k = 0; k < 3; ++k) row.push_back(s.pushPoint[k]);
        }
        rec.rows.push_back(std::move(row));
    }
    return rec;
}

bool samplesFromRecording(const model::Model& model, const Recording& rec,
                          std::vector<Sample>& out, std::string* error) {
    auto fail = [&](const std::string& message) {
        if (error) *error = message;
        return false;
    };
    for (size_t i = 0; i < rec.columns.size(); ++i)
        for (size_t j = 0; j < i; ++j)
            if (io::equalsIgnoreCase(rec.columns[i], rec.columns[j]))
                return fail("the column '" + rec.columns[i] + "' appears twice");
    // The column of every entry of a Sample, in makeRecording's order.
    std::vector<std::string> wanted = recordingColumns(model);
    for (size_t i = 0; i < wanted.size(); ++i)
        for (size_t j = 0; j < i; ++j)
            if (io::equalsIgnoreCase(wanted[i], wanted[j]))
                return fail("the model has two columns named '" + wanted[i] +
                            "' (a DOF or muscle name that clashes with another column)");
    // The neuron outputs and the perturbation values may be missing (recordings made
    // before Sinew wrote them): then the samples have none of that kind.
    const size_t np = model.perturbations.size();
    const size_t required = wanted.size() - model.neurons.size() - np;
    std::vector<int> at;
    bool outputs = true, values = true;
    for (size_t i = 0; i < wanted.size(); ++i) {
        const int c = rec.column(wanted[i]);
        const bool isValue = i >= wanted.size() - np;
        bool& kind = isValue ? values : outputs;
        if (c < 0 && i >= required) kind = false;
        if (c < 0 && i < required) return fail("the samples have no column '" + wanted[i] + "'");
        at.push_back(c);
    }
    // Only whole kinds are read: the columns of a missing kind are dropped.
    {
        std::vector<int> kept;
        for (size_t i = 0; i < at.size(); ++i) {
            const bool isValue = i >= wanted.size() - np;
            if (i >= required && !(isValue ? values : outputs)) continue;
            kept.push_back(at[i]);
        }
        std::vector<std::string> keptNames;
        for (size_t i = 0; i < wanted.size(); ++i) {
            const bool isValue = i >= wanted.size() - np;
            if (i >= required && !(isValue ? values : outputs)) continue;
            keptNames.push_back(wanted[i]);
        }
        at = std::move(kept);
        wanted = std::move(keptNames);
    }
    // The mouse push's columns, when the run was pushed (all of them, or it is not read).
    std::vector<int> pushAt;
    for (const std::string& c : pushColumns()) pushAt.push_back(rec.column(c));
    const std::vector<std::string> own = recordingColumns(model);
    bool hasPush = true;
    for (size_t k = 0; k < pushAt.size(); ++k)
        hasPush = hasPush && pushAt[k] >= 0 &&
                  std::none_of(own.begin(), own.end(), [&](const std::string& w) {
                      return io::equalsIgnoreCase(w, pushColumns()[k]);
                  });
    const auto order = model.dofOrder();
    const auto nd = static_cast<Eigen::Index>(order.size());
    const auto nm = static_cast<Eigen::Index>(model.muscles.size());
    std::vector<Sample> samples;
    samples.reserve(rec.rows.size());
    for (size_t r = 0; r < rec.rows.size(); ++r) {
        const auto& row = rec.rows[r];
        if (row.size() != rec.columns.size())
            return fail("sample " + std::to_string(r + 1) + " has " + std::to_string(row.size()) +
                        " values for " + std::to_string(rec.columns.size()) + " columns");
        for (size_t k = 0; k < at.size(); ++k)
            if (!std::isfinite(row[at[k]]))
                return fail("sample " + std::to_string(r + 1) + ": " + wanted[k] + " is not a number");
        Sample s;
        s.time = row[at[0]];
        if (!samples.empty() && !(s.time > samples.back().time))
            return fail("sample " + std::to_string(r + 1) + ": the time does not increase");
        s.positions.resize(nd);
        s.velocities.resize(nd);
        s.forces.resize(nm);
        s.activations.resize(nm);
        s.outputs.resize(outputs ? static_cast<Eigen::Index>(model.neurons.size()) : 0);
        s.perturbations.resize(values ? static_cast<Eigen::Index>(np) : 0);
        int k = 1;
        for (Eigen::VectorXd* v :
             {&s.positions, &s.velocities, &s.forces, &s.activations, &s.outputs, &s.perturbations})
            for (Eigen::Index i = 0; i < v->size(); ++i) (*v)[i] = row[at[k++]];
        if (hasPush) {
            for (int c = 0; c < 3; ++c) {
                s.pushForce[c] = row[pushAt[1 + c]];
                s.pushPoint[c] = row[pushAt[4 + c]];
            }
            if (!s.pushForce.allFinite() || !s.pushPoint.allFinite())
                return fail("sample " + std::to_string(r + 1) + ": the mouse push is not a number");
        }
        samples.push_back(std::move(s));
    }
    out = std::move(samples);
    return true;
}

std::string toCsv(const Recording& rec) {
    std::string out;
    for (size_t i = 0; i < rec.columns.size(); ++i) {
        if (i) out += ',';
        out += rec.columns[i];
    }
    out += '\n';
    for (const auto& row : rec.rows) {
        for (size_t i = 0; i < row.size(); ++i) {
            if (i) out += ',';
            appendNumber(out, row[i]);
        }
        out += '\n';
    }
    return out;
}

bool writeCsv(const std::string& path, const Recording& rec, std::string* error) {
    return io::writeFileAtomically(path, toCsv(rec), error);
}

bool parseCsv(const std::string& text, Recording& out, std::string* error) {
    out = Recording{};
    std::istringstream in(text);
    std::string line;
    int lineNo = 0;
    auto fail = [&](const std::string& m) {
        if (error) *error = "line " + std::to_string(lineNo) + ": " + m;
        return false;
    };
    auto split = [](const std::string& l) {
        std::vector<std::string> cells;
        std::string cell;
        std::istringstream ls(l);
        while (std::getline(ls, cell, ',')) cells.push_back(trim(cell));
        if (!l.empty() && l.back() == ',') cells.emplace_back();
        return cells;
    };
    while (std::getline(in, line)) {
        ++lineNo;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (trim(line).empty()) continue;
        auto cells = split(line);
        if (out.columns.empty()) {
            out.columns = cells;
            continue;
        }
        if (cells.size() != out.columns.size())
            return fail("expected " + std::to_string(out.columns.size()) + " values, found " +
                        std::to_string(cells.size()));
        std::vector<double> row(cells.size());
        for (size_t i = 0; i < cells.size(); ++i)
            if (!parseNumber(cells[i], row[i])) return fail("'" + cells[i] + "' is not a number");
        out.rows.push_back(std::move(row));
    }
    if (out.columns.empty()) return fail("no header row");
    return true;
}

bool readCsv(const std::string& path, Recording& out, std::string* error) {
    std::string text, e;
    if (!io::readTextFile(path, text, &e)) {
        if (error) *error = "cannot read " + path + ": " + e;
        return false;
    }
    if (!parseCsv(text, out, &e)) {
        if (error) *error = path + ": " + e;
        return false;
    }
    return true;
}

void setDynamic(io::Document& doc, const Recording& rec) {
    tinyxml2::XMLElement* root = doc.root();
    if (!root) {
        root = doc.xml().NewElement("NeuromechanicFile");
        doc.xml().InsertEndChild(root);
    }
    for (tinyxml2::XMLElement* old : io::children(root, "Dynamic")) root->DeleteChild(old);
    tinyxml2::XMLElement* dyn = doc.xml().NewElement("Dynamic");
    root->InsertEndChild(dyn);

    std::string cols;
    for (size_t i = 0; i < rec.columns.size(); ++i) {
        if (i) cols += ' ';
        cols += rec.columns[i];
    }
    tinyxml2::XMLElement* columns = doc.xml().NewElement("Columns");
    columns->SetText(cols.c_str());
    dyn->InsertEndChild(columns);

    std::string samples = "\n";
    for (const auto& row : rec.rows) {
        for (size_t i = 0; i < row.size(); ++i) {
            if (i) samples += ' ';
            appendNumber(samples, row[i]);
        }
        samples += '\n';
    }
    tinyxml2::XMLElement* rows = doc.xml().NewElement("Samples");
    rows->SetText(samples.c_str());
    dyn->InsertEndChild(rows);
}

bool readDynamic(const io::Document& doc, Recording& out, std::string* error) {
    out = Recording{};
    auto fail = [&](const std::string& m) {
        if (error) *error = m;
        return false;
    };
    const tinyxml2::XMLElement* root = doc.root();
    const tinyxml2::XMLElement* dyn = root ? io::firstChild(root, "Dynamic") : nullptr;
    if (!dyn) return fail("the file has no <Dynamic> element");
    const tinyxml2::XMLElement* columns = io::firstChild(dyn, "Columns");
    const tinyxml2::XMLElement* samples = io::firstChild(dyn, "Samples");
    if (!columns || !samples) return fail("<Dynamic> needs <Columns> and <Samples>");
    out.columns = words(io::textOf(columns));
    if (out.columns.empty()) return fail("<Dynamic><Columns> is empty");
    const auto values = words(io::textOf(samples));
    if (values.size() % out.columns.size() != 0)
        return fail("<Dynamic><Samples> holds " + std::to_string(values.size()) +
                    " numbers, not a multiple of the " + std::to_string(out.columns.size()) +
                    " columns");
    const size_t n = out.columns.size();
    for (size_t r = 0; r < values.size() / n; ++r) {
        std::vector<double> row(n);
        for (size_t c = 0; c < n; ++c)
            if (!parseNumber(values[r * n + c], row[c]))
                return fail("<Dynamic><Samples>: '" + values[r * n + c] + "' is not a number");
        out.rows.push_back(std::move(row));
    }
    return true;
}

bool saveNmco(const io::Document& doc, const Recording& rec, const std::string& path,
              std::string* error) {
    io::Document copy;
    copy.copyFrom(doc);
    setDynamic(copy, rec);
    return copy.saveFile(path, error);
}

}  // namespace sinew::dynamics
