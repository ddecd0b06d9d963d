#pragma once
// Makes a live XML tree equal to another one while keeping every node that already matches.
// Undo, redo and refused edits restore a Document snapshot this way instead of replacing the
// tree, so element pointers held by the model tree stay valid and unchanged elements keep
// the line numbers they were parsed with (diagnostics keep pointing into the file on disk).
#include <tinyxml2.h>

namespace sinew::gui {

// Turns `live` into a copy of `target` (children, text, attributes). Returns true when the
// element structure changed (an element was added, removed or replaced), i.e. when pointers
// into the old tree may dangle.
bool syncTree(tinyxml2::XMLNode* live, const tinyxml2::XMLNode* target);

}  // namespace sinew::gui
