#pragma once
// Where an element is in its Document, as steps from the top: each step the element's tag,
// its Name (when it has one) and its index among the siblings with that same tag and Name.
// Unlike a pointer, a path means the same element in a copy of the Document (the undo
// stack's snapshots are copies) and after edits elsewhere in the tree, and it resolves to
// nothing once the element is gone. Views keep paths and resolve them inside an edit, so no
// edit writes through a pointer taken earlier.
//
// A named element is found by its name, so removing a sibling does not move its path to
// another element. Unnamed repeats (a muscle's path points) have only their place: after an
// earlier sibling of the same tag is removed, the path of the second names the one that was
// third.
#include <optional>
#include <string>
#include <vector>

#include <tinyxml2.h>

namespace sinew::io {

class Document;

class ElementPath {
public:
    struct Step {
        std::string tag;                  // as written
        std::optional<std::string> name;  // the Name attribute, when there is one
        int index = 0;                    // among the siblings of the same tag and Name, from 0
        bool operator==(const Step& o) const {
            return tag == o.tag && name == o.name && index == o.index;
        }
    };

    // The empty path: resolves to nothing.
    ElementPath() = default;
    // The path of e in its document; empty for null or an element outside any document.
    static ElementPath of(const tinyxml2::XMLElement* e);

    // The element at this path in doc, null when there is none (any longer).
    tinyxml2::XMLElement* resolve(Document& doc) const;
    const tinyxml2::XMLElement* resolve(const Document& doc) const;

    bool empty() const { return steps_.empty(); }
    const std::vector<Step>& steps() const { return steps_; }
    // For messages, as io::pathOf spells it with the place of a repeat after '#' (from 1)
    // when it is not the first: "NeuromechanicFile/Muscles/Muscle[m1]/MusclePath/Point#2".
    std::string toString() const;

    bool operator==(const ElementPath& o) const { return steps_ == o.steps_; }
    bool operator!=(const ElementPath& o) const { return !(*this == o); }

private:
    std::vector<Step> steps_;
};

}  // namespace sinew::io
