#pragma once
// The body file as a lossless XML tree: every element, attribute, comment and unknown tag
// kept with its original spelling; lookups are case-insensitive. This is what users edit
// (the GUI tree, CLI --set, equilibration results); the Model is compiled from it.
#include <memory>
#include <string>
#include <vector>

#include <tinyxml2.h>

namespace sinew::io {

struct SourceLayout;

// Case-insensitive comparison of tag, attribute, object names and enumerated values.
bool equalsIgnoreCase(const char* a, const char* b);
bool equalsIgnoreCase(const std::string& a, const std::string& b);
// ASCII lower case, for case-insensitive keys.
std::string toLower(std::string s);

// Child/attribute lookups that ignore case. Null when absent.
const tinyxml2::XMLElement* firstChild(const tinyxml2::XMLNode* parent, const char* tag);
tinyxml2::XMLElement* firstChild(tinyxml2::XMLNode* parent, const char* tag);
std::vector<const tinyxml2::XMLElement*> children(const tinyxml2::XMLNode* parent,
                                                  const char* tag);
std::vector<tinyxml2::XMLElement*> children(tinyxml2::XMLNode* parent, const char* tag);
const char* attribute(const tinyxml2::XMLElement* e, const char* name);
// Sets an attribute, reusing the existing spelling of its name when present.
void setAttribute(tinyxml2::XMLElement* e, const char* name, const char* value);
// The element's Name attribute (case-insensitive), or "" when absent.
std::string nameOf(const tinyxml2::XMLElement* e);
// Sets the text of e, replacing its text children but keeping element children.
void setText(tinyxml2::XMLElement* e, const std::string& text);
// The element's own text (concatenated text children), "" when none.
std::string textOf(const tinyxml2::XMLElement* e);
// "NeuromechanicFile/Bodies/RigidBody[link1]/Mass": where an element is, for messages.
std::string pathOf(const tinyxml2::XMLElement* e);

struct LoadError {
    int line = 0;
    std::string message;
};

class Document {
public:
    Document();
    ~Document();
    Document(const Document&) = delete;
    Document& operator=(const Document&) = delete;

    // Parses a file or a string. On failure returns false and fills error; the document is
    // then empty, and error has the line and a message in the user's words. Refuses input
    // larger than 256 MiB (io/TextInput.h), text that is not UTF-8 or holds characters XML
    // forbids, nesting deeper than tinyxml2 allows, and a second root element.
    [[nodiscard]] bool loadFile(const std::string& path, LoadError* error);
    [[nodiscard]] bool loadString(const std::string& xml, const std::string& path,
                                  LoadError* error);

    // Writes the whole tree back. Atomic: writes path.tmp-XXXX in the same folder, flushes,
    // then renames over path; on any failure path is untouched and error says why.
    // Elements untouched since the load are written as they were (their whitespace and
    // spelling); changed and new ones are indented like their siblings.
    [[nodiscard]] bool saveFile(const std::string& path, std::string* error) const;
    std::string toString() const;

    // Copies the whole tree of other into this document (for undo snapshots).
    void copyFrom(const Document& other);

    const std::string& path() const { return path_; }
    void setPath(std::string p) { path_ = std::move(p); }

    tinyxml2::XMLDocument& xml() { return *xml_; }
    const tinyxml2::XMLDocument& xml() const { return *xml_; }
    // The <NeuromechanicFile> root (any case), or null.
    tinyxml2::XMLElement* root();
    const tinyxml2::XMLElement* root() const;

private:
    std::unique_ptr<tinyxml2::XMLDocument> xml_;
    std::string path_;
    std::shared_ptr<const SourceLayout> layout_;  // the text loaded, null for none
};

}  // namespace sinew::io
