#pragma once
// The text a Document was loaded from, so that a save writes what was not changed exactly as
// it was written (its whitespace, attribute quotes, entities): diffs of saved files stay as
// small as the edits. tinyxml2 keeps no positions, so the text is scanned once more and its
// nodes matched to a copy of the tree as loaded, node for node.
#include <cstddef>
#include <memory>
#include <string>
#include <unordered_map>

#include <tinyxml2.h>

namespace sinew::io {

struct SourceLayout {
    struct Span {
        std::size_t start = 0;       // where the node starts ('<' of a tag, a text's first byte)
        std::size_t openEnd = 0;     // after an element's start tag
        std::size_t closeStart = 0;  // an element's end tag ("</"); openEnd when it has none
        std::size_t end = 0;         // after the node
        std::size_t leadStart = 0;   // the whitespace before it begins here
    };
    std::string text;
    std::unique_ptr<tinyxml2::XMLDocument> pristine;           // the tree as loaded
    std::unordered_map<const tinyxml2::XMLNode*, Span> spans;  // of pristine's nodes
};

// The layout of a document just parsed from `text`; null when the text's nodes cannot be
// matched to the tree (a save then re-indents the whole file).
std::shared_ptr<const SourceLayout> makeSourceLayout(const std::string& text,
                                                     const tinyxml2::XMLDocument& parsed);

// The document as text: nodes equal to the loaded ones as they were written, the others
// printed and indented like their siblings.
std::string printWithLayout(const tinyxml2::XMLDocument& doc, const SourceLayout& layout);

}  // namespace sinew::io
