#pragma once
// The rendering preferences the application uses, read from and written to the preferences
// file the CLI reads too (render::defaultPreferencesPath(): $SINEW_PREFERENCES, else
// ~/.config/sinew/preferences.json). Changes apply live: everything drawn listens to
// changed(). The window's own settings (Equilibrate while dragging) are kept in the same
// file's "Gui" section, which `sinew render` ignores and savePreferences keeps.
#include <QObject>
#include <QString>

#include "sinew/render/RenderPreferences.h"

namespace sinew::gui {

class PreferencesStore : public QObject {
    Q_OBJECT
public:
    // Loads `path` (empty: the default path). A malformed file gives the defaults and a
    // message through loadMessage().
    explicit PreferencesStore(QString path = {}, QObject* parent = nullptr);

    const render::RenderPreferences& preferences() const { return prefs_; }
    const QString& path() const { return path_; }
    // What went wrong while loading ("" when nothing did).
    const QString& loadMessage() const { return loadMessage_; }

    // Applies new preferences live (emits changed() when they differ).
    void setPreferences(const render::RenderPreferences& prefs);
    // Writes them to the file; false with a message on failure.
    bool save(QString* error = nullptr) const;

    // Gui/EquilibrateWhileDragging (false by default). Setting it writes the file's "Gui"
    // section at once (the other sections are kept); false with a message on failure.
    bool equilibrateWhileDragging() const { return equilibrateWhileDragging_; }
    bool setEquilibrateWhileDragging(bool on, QString* error = nullptr);

signals:
    void changed();

private:
    QString path_;
    QString loadMessage_;
    render::RenderPreferences prefs_;
    bool equilibrateWhileDragging_ = false;
};

}  // namespace sinew::gui
