// The preferences file: JSON, {"Rendering": {...}} plus whatever other sections the GUI keeps.
#include <unistd.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

#include "sinew/render/RenderPreferences.h"

#include "sinew/io/Document.h"

#include "sinew/io/AtomicFile.h"
#include "sinew/io/TextInput.h"

namespace sinew::render {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kSection = "Rendering";

json colorJson(const Color& c) { return json::array({c.r, c.g, c.b}); }

// A JSON value as the text setPreference takes.
bool valueText(const json& v, std::string& out) {
    if (v.is_boolean()) { out = v.get<bool>() ? "true" : "false"; return true; }
    if (v.is_number()) {
        std::ostringstream s;
        s.precision(17);
        s << v.get<double>();
        out = s.str();
        return true;
    }
    if (v.is_string()) { out = v.get<std::string>(); return true; }
    if (v.is_array()) {
        out.clear();
        for (const json& x : v) {
            if (!x.is_number()) return false;
            std::string part;
            valueText(x, part);
            out += (out.empty() ? "" : ",") + part;
        }
        return true;
    }
    return false;
}

const json* findKey(const json& object, const std::string& key) {
    for (auto it = object.begin(); it != object.end(); ++it)
        if (io::toLower(it.key()) == io::toLower(key)) return &it.value();
    return nullptr;
}

// {"Enabled": bool, "Color": [r,g,b]} sets both fields without touching the other
// saturation colour (the file is a picture of the struct).
bool readSaturation(const json& v, SaturationColor& out, std::string& why) {
    if (!v.is_object()) {
        why = "expected {\"Enabled\": true/false, \"Color\": [r, g, b]}";
        return false;
    }
    SaturationColor s = out;
    if (const json* e = findKey(v, "Enabled")) {
        if (!e->is_boolean()) { why = "Enabled must be true or false"; return false; }
        s.enabled = e->get<bool>();
    }
    if (const json* c = findKey(v, "Color")) {
        std::string text;
        if (!valueText(*c, text) || !parseColor(text, s.color, &why)) {
            if (why.empty()) why = "Color must be [r, g, b]";
            return false;
        }
    }
    out = s;
    return true;
}

void appendError(std::string& all, const std::string& one) {
    all += (all.empty() ? "" : "; ") + one;
}

}  // namespace

std::string defaultPreferencesPath() {
    if (const char* p = std::getenv("SINEW_PREFERENCES"); p && *p) return p;
    if (const char* x = std::getenv("XDG_CONFIG_HOME"); x && *x)
        return (fs::path(x) / "sinew" / "preferences.json").string();
    const char* home = std::getenv("HOME");
    return (fs::path(home && *home ? home : ".") / ".config" / "sinew" / "preferences.json").string();
}

RenderPreferences loadPreferences(const std::string& path, std::string* error) {
    if (error) error->clear();
    RenderPreferences defaults;
    std::error_code ec;
    if (!fs::exists(path, ec)) return defaults;

    std::string text, why;
    if (!io::readTextFile(path, text, &why)) {
        if (error) *error = path + ": cannot be read (" + why + "); using default preferences";
        return defaults;
    }
    const json doc = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded() || !doc.is_object()) {
        if (error) *error = path + ": not a JSON object; using default preferences";
        return defaults;
    }
    const json* section = findKey(doc, kSection);
    if (section && !section->is_object()) {
        if (error) *error = path + ": \"Rendering\" is not an object; using default preferences";
        return defaults;
    }
    const json& values = section ? *section : doc;  // also accept the keys at the top level

    RenderPreferences prefs;
    std::string problems;
    for (auto it = values.begin(); it != values.end(); ++it) {
        const std::string key = io::toLower(it.key());
        std::string why;
        bool known = false;
        for (const std::string& name : preferenceNames())
            if (io::toLower(name) == key) known = true;
        if (!known) {
            if (section) appendError(problems, "unknown preference \"" + it.key() + "\" ignored");
            continue;
        }
        bool ok = true;
        if (key == "saturatedforcecolor" && it.value().is_object()) {
            ok = readSaturation(it.value(), prefs.saturatedForceColor, why);
        } else if (key == "saturatedactivationcolor" && it.value().is_object()) {
            ok = readSaturation(it.value(), prefs.saturatedActivationColor, why);
        } else {
            std::string text;
            if (!valueText(it.value(), text)) {
                ok = false;
                why = it.key() + ": unsupported JSON value";
            } else {
                ok = setPreference(prefs, it.key(), text, &why);
            }
        }
        if (!ok) appendError(problems, it.key() + ": " + why + " (default kept)");
    }
    if (!problems.empty() && error) *error = path + ": " + problems;
    return prefs;
}

bool savePreferences(const RenderPreferences& p, const std::string& path, std::string* error) {
    if (error) error->clear();
    json doc = json::object();
    {  // keep other sections of an existing file
        std::string text;
        if (io::readTextFile(path, text, nullptr)) {
            json old = json::parse(text, nullptr, false);
            if (!old.is_discarded() && old.is_object()) doc = std::move(old);
        }
    }
    for (auto it = doc.begin(); it != doc.end();) {  // drop the old section, any spelling
        if (io::toLower(it.key()) == io::toLower(kSection)) it = doc.erase(it);
        else ++it;
    }
    json r = json::object();
    r["MusclePathVisible"] = p.musclePathVisible;
    r["MuscleColor"] = colorJson(p.muscleColor);
    r["SaturatedForceColor"] = {{"Enabled", p.saturatedForceColor.enabled},
                                {"Color", colorJson(p.saturatedForceColor.color)}};
    r["SaturatedActivationColor"] = {{"Enabled", p.saturatedActivationColor.enabled},
                                     {"Color", colorJson(p.saturatedActivationColor.color)}};
    r["LowForceSaturation"] = p.lowForceSaturation;
    r["HighForceSaturation"] = p.highForceSaturation;
    r["BackgroundColor"] = colorJson(p.backgroundColor);
    r["ShowBodyFrames"] = p.showBodyFrames;
    r["ShowGrid"] = p.showGrid;
    r["ShowLegend"] = p.showLegend;
    r["BodyColor"] = colorJson(p.bodyColor);
    r["MuscleLineWidth"] = p.muscleLineWidth;
    doc[kSection] = std::move(r);

    const fs::path target(path);
    std::error_code ec;
    if (target.has_parent_path()) fs::create_directories(target.parent_path(), ec);
    return io::writeFileAtomically(path, doc.dump(2) + "\n", error);
}

}  // namespace sinew::render
