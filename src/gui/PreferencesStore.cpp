#include "PreferencesStore.h"

#include <filesystem>
#include <nlohmann/json.hpp>

#include "sinew/io/AtomicFile.h"
#include "sinew/io/TextInput.h"

namespace sinew::gui {

namespace {

constexpr const char* kGuiSection = "Gui";
constexpr const char* kLiveKey = "EquilibrateWhileDragging";

// The whole file as JSON (an empty object when it is missing or not a JSON object).
nlohmann::json readFile(const QString& path) {
    std::string text;
    if (!io::readTextFile(path.toStdString(), text, nullptr)) return nlohmann::json::object();
    nlohmann::json doc = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    return !doc.is_discarded() && doc.is_object() ? doc : nlohmann::json::object();
}

}  // namespace

PreferencesStore::PreferencesStore(QString path, QObject* parent)
    : QObject(parent),
      path_(path.isEmpty() ? QString::fromStdString(render::defaultPreferencesPath())
                           : std::move(path)) {
    std::string error;
    prefs_ = render::loadPreferences(path_.toStdString(), &error);
    if (!error.empty()) loadMessage_ = QString::fromStdString(error);
    const nlohmann::json doc = readFile(path_);
    if (auto gui = doc.find(kGuiSection); gui != doc.end() && gui->is_object())
        if (auto live = gui->find(kLiveKey); live != gui->end() && live->is_boolean())
            equilibrateWhileDragging_ = live->get<bool>();
}

void PreferencesStore::setPreferences(const render::RenderPreferences& prefs) {
    if (prefs == prefs_) return;
    prefs_ = prefs;
    emit changed();
}

bool PreferencesStore::save(QString* error) const {
    std::string why;
    if (!render::savePreferences(prefs_, path_.toStdString(), &why)) {
        if (error) *error = QString::fromStdString(why);
        return false;
    }
    return true;
}

bool PreferencesStore::setEquilibrateWhileDragging(bool on, QString* error) {
    if (on == equilibrateWhileDragging_) return true;  // e.g. the box set from the file
    equilibrateWhileDragging_ = on;
    nlohmann::json doc = readFile(path_);
    if (auto gui = doc.find(kGuiSection); gui == doc.end() || !gui->is_object())
        doc[kGuiSection] = nlohmann::json::object();
    doc[kGuiSection][kLiveKey] = on;
    const std::filesystem::path target(path_.toStdString());
    std::error_code ec;
    if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path(), ec);
    std::string why;
    if (!io::writeFileAtomically(target.string(), doc.dump(2) + "\n", &why)) {
        if (error) *error = QString::fromStdString(why);
        return false;
    }
    return true;
}

}  // namespace sinew::gui
