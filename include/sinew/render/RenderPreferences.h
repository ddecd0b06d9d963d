#pragma once
// The rendering preferences of the seed tutorial (Preferences -> Rendering -> Muscles) plus a
// few of ours, shared by the GUI, `sinew render --pref NAME=VALUE` and the preferences file.
// Names are the seed's spelling and are matched case-insensitively; see docs/rendering.md.
#include <string>
#include <vector>

#include "sinew/render/Color.h"

namespace sinew::render {

// A saturation colour: the colour muscles reach at the high end of the ramp, and whether it
// is in use. At most one of SaturatedForceColor / SaturatedActivationColor is enabled.
struct SaturationColor {
    bool enabled = false;
    Color color;

    friend bool operator==(const SaturationColor&, const SaturationColor&) = default;
};

struct RenderPreferences {
    // true: muscles as thick lines through their path points; false: fusiform solids whose
    // largest cross-section is MaxForce / MuscleSpecificTension.
    bool musclePathVisible = true;
    Color muscleColor{0.8, 0.1, 0.1};
    SaturationColor saturatedForceColor{false, {1.0, 1.0, 0.0}};
    SaturationColor saturatedActivationColor{false, {0.0, 0.8, 0.2}};
    double lowForceSaturation = 0;    // N: force drawn in MuscleColor
    double highForceSaturation = 80;  // N: force drawn in SaturatedForceColor
    Color backgroundColor{0.96, 0.96, 0.96};
    bool showBodyFrames = false;
    bool showGrid = true;
    // Ours (not in the seed):
    bool showLegend = true;            // colour legend when a saturation colour is enabled
    Color bodyColor{0.70, 0.74, 0.80};
    double muscleLineWidth = 5;        // line-mode muscles, pixels at 1080 image rows

    friend bool operator==(const RenderPreferences&, const RenderPreferences&) = default;
};

// Every name setPreference accepts, in the seed's spelling.
const std::vector<std::string>& preferenceNames();

// Sets one preference from text. Colours are "r,g,b" with components in 0..1 (commas or
// spaces); booleans true/false/1/0/on/off/yes/no; numbers as in C. Setting
// SaturatedForceColor to a colour (or "true") enables it and disables
// SaturatedActivationColor, and vice versa; "false"/"off"/"none" disables it. Returns false
// with a message (and leaves `prefs` unchanged) on an unknown name or a bad value.
[[nodiscard]] bool setPreference(RenderPreferences& prefs, const std::string& name,
                                 const std::string& value, std::string* error);

// "NAME=VALUE" (the CLI's --pref argument) through setPreference.
[[nodiscard]] bool applyPreferenceAssignment(RenderPreferences& prefs,
                                             const std::string& assignment, std::string* error);

// The current value as setPreference would accept it ("" for an unknown name).
std::string preferenceValue(const RenderPreferences& prefs, const std::string& name);

[[nodiscard]] bool parseColor(const std::string& text, Color& out, std::string* error);
std::string formatColor(const Color& c);

// $SINEW_PREFERENCES if set, else $XDG_CONFIG_HOME/sinew/preferences.json, else
// ~/.config/sinew/preferences.json.
std::string defaultPreferencesPath();

// Reads the "Rendering" object of a JSON preferences file. A missing file gives the
// defaults and no error; a malformed file gives the defaults plus a message in *error; a bad
// value for one key keeps that key's default and is reported. Never throws.
RenderPreferences loadPreferences(const std::string& path, std::string* error = nullptr);

// Writes the preferences as the file's "Rendering" object, keeping any other top-level keys
// an existing file has (the GUI keeps its own sections there). Atomic: a temporary file in
// the same folder, then rename. Creates the folder if needed.
[[nodiscard]] bool savePreferences(const RenderPreferences& prefs, const std::string& path,
                                   std::string* error = nullptr);

}  // namespace sinew::render
