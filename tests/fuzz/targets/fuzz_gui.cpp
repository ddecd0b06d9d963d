// libFuzzer target: the GUI's load path on Qt's offscreen platform. The input is a body
// file, optionally followed by a NUL byte and an edit: one byte choosing an element of the
// model tree, the rest the new value typed into its Value cell. One main window serves
// every input, as one window serves a user opening file after file.
#include <QApplication>
#include <QModelIndex>
#include <QTemporaryDir>
#include <QTest>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "GuiTestSupport.h"
#include "MainWindow.h"
#include "ModelTreeDock.h"
#include "ModelTreeModel.h"

using namespace sinew::gui;

namespace {

struct Gui {
    std::unique_ptr<QApplication> app;
    std::unique_ptr<QTemporaryDir> dir;
    sinew::testing::TestWindow window;
};

Gui* gui = nullptr;

// Every index of the tree, depth first.
void collect(const QAbstractItemModel* m, const QModelIndex& parent,
             std::vector<QModelIndex>& out) {
    for (int r = 0; r < m->rowCount(parent); ++r) {
        const QModelIndex i = m->index(r, 0, parent);
        out.push_back(i);
        collect(m, i, out);
    }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
    gui = new Gui;
    gui->app = std::make_unique<QApplication>(*argc, *argv);
    sinew::testing::isolateEnvironment();
    gui->dir = std::make_unique<QTemporaryDir>();
    gui->window = sinew::testing::openWindow(QString());
    // The window closes, then the application ends, when libFuzzer calls exit(): before
    // Qt's own global objects (the font database, made while the window opened) are
    // destroyed, as in sinew-gui's main(). A static Gui would be destroyed after them.
    std::atexit([] {
        delete gui;
        gui = nullptr;
    });
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string input(reinterpret_cast<const char*>(data), size);
    const std::size_t nul = input.find('\0');
    const std::string file = input.substr(0, nul);
    const std::string path = (gui->dir->path() + "/fuzz.nmcb").toStdString();
    { std::ofstream(path, std::ios::binary) << file; }
    MainWindow* w = gui->window.window.get();
    if (!w->openFile(QString::fromStdString(path))) return 0;
    if (nul != std::string::npos && nul + 1 < input.size()) {
        ModelTreeModel* m = w->modelTree()->treeModel();
        std::vector<QModelIndex> all;
        collect(m, QModelIndex(), all);
        if (!all.empty()) {
            const QModelIndex element =
                all[static_cast<unsigned char>(input[nul + 1]) % all.size()];
            const QModelIndex value = element.sibling(element.row(), ModelTreeModel::ValueColumn);
            m->setData(value, QString::fromUtf8(input.substr(nul + 2)), Qt::EditRole);
        }
    }
    QCoreApplication::processEvents();
    return 0;
}
