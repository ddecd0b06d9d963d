#include "sinew/io/Document.h"

#include "sinew/io/AtomicFile.h"
#include "sinew/io/TextInput.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <strings.h>

#include "SourceLayout.h"

namespace sinew::io {

namespace {
std::unique_ptr<tinyxml2::XMLDocument> newXml() {
    // Whitespace preserved so that text values (matrices of numbers) come back unchanged.
    return std::make_unique<tinyxml2::XMLDocument>(true, tinyxml2::PRESERVE_WHITESPACE);
}

// tinyxml2's error in the user's words: what is wrong and what to write instead.
std::string parseErrorText(const tinyxml2::XMLDocument& xml, tinyxml2::XMLError rc) {
    // tinyxml2 names the element involved in its own text: "...: XMLElement name=b".
    std::string element;
    if (const char* detail = xml.ErrorStr())
        if (const char* at = std::strstr(detail, "XMLElement name=")) element = at + 16;
    const std::string of = element.empty() ? "" : " <" + element + ">";
    using namespace tinyxml2;
    switch (rc) {
        case XML_ERROR_MISMATCHED_ELEMENT:
            return "an end tag does not match the open element" + of +
                   " (each <Name> needs its "
                   "own </Name>, spelt the same, case included)";
        case XML_ERROR_PARSING_ELEMENT:
            return "a tag is malformed or not closed with '>' (a '<' inside text must be written "
                   "&lt;)";
        case XML_ERROR_PARSING_ATTRIBUTE:
            return "an attribute of" + (of.empty() ? std::string(" an element") : of) +
                   " is malformed (write Name=\"value\", the value in quotes, each attribute once)";
        case XML_ERROR_PARSING_TEXT:
            return "text outside the root element (everything must be inside "
                   "<NeuromechanicFile> ... </NeuromechanicFile>)";
        case XML_ERROR_PARSING_CDATA: return "a <![CDATA[ section is not closed with ]]>";
        case XML_ERROR_PARSING_COMMENT: return "a comment <!-- is not closed with -->";
        case XML_ERROR_PARSING_DECLARATION:
            return "the declaration <?xml ... ?> is malformed or not closed with ?>";
        case XML_ERROR_PARSING_UNKNOWN: return "a <! ... > construct is malformed or not closed";
        case XML_ERROR_EMPTY_DOCUMENT: return "the file is empty; expected <NeuromechanicFile>";
        case XML_ELEMENT_DEPTH_EXCEEDED:
            return "elements nested deeper than " + std::to_string(TINYXML2_MAX_ELEMENT_DEPTH) +
                   " levels";
        case XML_ERROR_PARSING:
            // tinyxml2 gives the line where the innermost open element starts.
            return "the file ends before every element is closed (the element that starts on "
                   "this line has no end tag), or a tag name here is invalid (names start with "
                   "a letter or _)";
        default: return XMLDocument::ErrorIDToName(rc);
    }
}

// The encoding an <?xml ...?> declaration names, or "".
std::string declaredEncoding(const std::string& text) {
    if (text.compare(0, 5, "<?xml") != 0) return {};
    const std::size_t end = text.find("?>");
    const std::size_t at = text.find("encoding", 0);
    if (at == std::string::npos || at > end) return {};
    const std::size_t q = text.find_first_of("\"'", at);
    if (q == std::string::npos || q > end) return {};
    const std::size_t close = text.find(text[q], q + 1);
    if (close == std::string::npos || close > end) return {};
    return text.substr(q + 1, close - q - 1);
}

// A character XML allows (the Char production of XML 1.0).
bool xmlChar(char32_t c) {
    return c == 0x9 || c == 0xA || c == 0xD || (c >= 0x20 && c <= 0xD7FF) ||
           (c >= 0xE000 && c <= 0xFFFD) || (c >= 0x10000 && c <= 0x10FFFF);
}

// The first character reference (&#...;) outside comments and CDATA to a character XML
// does not allow: tinyxml2 would decode &#xD800; to bytes that are not UTF-8 and &#0; to
// the end of the string. Fills *line and *message; false when there is none.
bool badCharacterReference(const std::string& text, int* line, std::string* message) {
    int lineNo = 1;
    std::size_t lineStart = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (c == '\n') {
            ++lineNo;
            lineStart = i + 1;
            continue;
        }
        if (c == '<') {
            const char* close = text.compare(i, 4, "<!--") == 0        ? "-->"
                                : text.compare(i, 9, "<![CDATA[") == 0 ? "]]>"
                                                                       : nullptr;
            if (!close) continue;
            const std::size_t end = text.find(close, i + 4);
            if (end == std::string::npos) return false;  // the parser reports it
            for (; i < end; ++i)
                if (text[i] == '\n') ++lineNo, lineStart = i + 1;
            continue;
        }
        if (c != '&' || i + 2 >= text.size() || text[i + 1] != '#') continue;
        const bool hex = text[i + 2] == 'x';
        std::size_t j = i + (hex ? 3 : 2);
        std::uint32_t cp = 0;
        bool digits = false, tooBig = false;
        for (; j < text.size(); ++j) {
            const char d = text[j];
            int v = -1;
            if (d >= '0' && d <= '9') v = d - '0';
            else if (hex && d >= 'a' && d <= 'f') v = d - 'a' + 10;
            else if (hex && d >= 'A' && d <= 'F') v = d - 'A' + 10;
            if (v < 0) break;
            digits = true;
            cp = cp * (hex ? 16 : 10) + static_cast<std::uint32_t>(v);
            if (cp > 0x10FFFF) tooBig = true, cp = 0x110000;
        }
        if (!digits || j >= text.size() || text[j] != ';') continue;  // not a reference
        if (!tooBig && xmlChar(cp)) continue;
        *line = lineNo;
        char what[32];
        std::snprintf(what, sizeof what, tooBig ? "beyond U+10FFFF" : "U+%04X", cp);
        *message = "the character reference " + text.substr(i, j - i + 1) + " at column " +
                   std::to_string(i - lineStart + 1) + " stands for " + what +
                   ", which XML does not allow";
        return true;
    }
    return false;
}

// The first end tag with no element open (</B> after the root, or before it). tinyxml2
// stops there without an error and drops the rest of the file. Tags are counted outside
// comments, CDATA, <?...?> and <!...>, and attribute values are skipped.
bool strayEndTag(const std::string& text, int* line, std::string* name) {
    int lineNo = 1, depth = 0;
    auto skipTo = [&](std::size_t& i, const char* close) {
        const std::size_t end = text.find(close, i);
        const std::size_t stop = end == std::string::npos ? text.size() : end;
        for (; i < stop; ++i)
            if (text[i] == '\n') ++lineNo;
    };
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] == '\n') ++lineNo;
        if (text[i] != '<') continue;
        if (text.compare(i, 4, "<!--") == 0) skipTo(i, "-->");
        else if (text.compare(i, 9, "<![CDATA[") == 0) skipTo(i, "]]>");
        else if (text.compare(i, 2, "<?") == 0) skipTo(i, "?>");
        else if (text.compare(i, 2, "<!") == 0) skipTo(i, ">");
        else if (text.compare(i, 2, "</") == 0) {
            if (--depth >= 0) continue;
            const std::size_t end = text.find_first_of(">\n\t\r ", i + 2);
            *line = lineNo;
            *name = text.substr(i + 2, std::min(end, text.size()) - i - 2);
            return true;
        } else {
            char quote = 0;  // inside an attribute value
            std::size_t j = i + 1;
            for (; j < text.size() && (quote || text[j] != '>'); ++j) {
                if (text[j] == '\n') ++lineNo;
                if (quote ? text[j] == quote : text[j] == '"' || text[j] == '\'')
                    quote = quote ? 0 : text[j];
            }
            if (j >= text.size() || text[j - 1] != '/') ++depth;
            i = j;
        }
    }
    return false;
}
}  // namespace

bool equalsIgnoreCase(const char* a, const char* b) {
    if (!a || !b) return a == b;
    return strcasecmp(a, b) == 0;
}
bool equalsIgnoreCase(const std::string& a, const std::string& b) {
    return a.size() == b.size() && strcasecmp(a.c_str(), b.c_str()) == 0;
}

std::string toLower(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

const tinyxml2::XMLElement* firstChild(const tinyxml2::XMLNode* parent, const char* tag) {
    if (!parent) return nullptr;
    for (auto* e = parent->FirstChildElement(); e; e = e->NextSiblingElement())
        if (equalsIgnoreCase(e->Name(), tag)) return e;
    return nullptr;
}
tinyxml2::XMLElement* firstChild(tinyxml2::XMLNode* parent, const char* tag) {
    return const_cast<tinyxml2::XMLElement*>(
        firstChild(static_cast<const tinyxml2::XMLNode*>(parent), tag));
}
std::vector<const tinyxml2::XMLElement*> children(const tinyxml2::XMLNode* parent,
                                                  const char* tag) {
    std::vector<const tinyxml2::XMLElement*> out;
    if (!parent) return out;
    for (auto* e = parent->FirstChildElement(); e; e = e->NextSiblingElement())
        if (!tag || equalsIgnoreCase(e->Name(), tag)) out.push_back(e);
    return out;
}
std::vector<tinyxml2::XMLElement*> children(tinyxml2::XMLNode* parent, const char* tag) {
    std::vector<tinyxml2::XMLElement*> out;
    if (!parent) return out;
    for (auto* e = parent->FirstChildElement(); e; e = e->NextSiblingElement())
        if (!tag || equalsIgnoreCase(e->Name(), tag)) out.push_back(e);
    return out;
}

const char* attribute(const tinyxml2::XMLElement* e, const char* name) {
    if (!e) return nullptr;
    for (auto* a = e->FirstAttribute(); a; a = a->Next())
        if (equalsIgnoreCase(a->Name(), name)) return a->Value();
    return nullptr;
}

void setAttribute(tinyxml2::XMLElement* e, const char* name, const char* value) {
    for (auto* a = e->FirstAttribute(); a; a = a->Next())
        if (equalsIgnoreCase(a->Name(), name)) {
            e->SetAttribute(a->Name(), value);
            return;
        }
    e->SetAttribute(name, value);
}

std::string nameOf(const tinyxml2::XMLElement* e) {
    const char* n = attribute(e, "Name");
    return n ? std::string(n) : std::string();
}

std::string textOf(const tinyxml2::XMLElement* e) {
    std::string out;
    if (!e) return out;
    for (auto* n = e->FirstChild(); n; n = n->NextSibling())
        if (auto* t = n->ToText()) out += t->Value();
    return out;
}

void setText(tinyxml2::XMLElement* e, const std::string& text) {
    // Remove the old text nodes, keep comments and child elements in place.
    tinyxml2::XMLNode* firstText = nullptr;
    for (auto* n = e->FirstChild(); n;) {
        auto* next = n->NextSibling();
        if (n->ToText()) {
            if (!firstText) firstText = n;
            else e->DeleteChild(n);
        }
        n = next;
    }
    if (firstText) {
        firstText->SetValue(text.c_str());
    } else {
        auto* t = e->GetDocument()->NewText(text.c_str());
        if (e->FirstChild()) e->InsertFirstChild(t);
        else e->InsertEndChild(t);
    }
}

std::string pathOf(const tinyxml2::XMLElement* e) {
    std::vector<std::string> parts;
    for (const tinyxml2::XMLNode* n = e; n && n->ToElement(); n = n->Parent()) {
        const auto* el = n->ToElement();
        std::string part = el->Name();
        std::string name = nameOf(el);
        if (!name.empty()) part += "[" + name + "]";
        parts.push_back(part);
    }
    std::string out;
    for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
        if (!out.empty()) out += '/';
        out += *it;
    }
    return out;
}

Document::Document() : xml_(newXml()) {}
Document::~Document() = default;

bool Document::loadFile(const std::string& path, LoadError* error) {
    path_ = path;
    xml_ = newXml();
    layout_.reset();
    std::string text, why;
    int line = 0;
    if (!readTextFile(path, text, &why, &line)) {
        if (error) *error = {line, why};
        return false;
    }
    return loadString(text, path, error);
}

bool Document::loadString(const std::string& text, const std::string& path, LoadError* error) {
    path_ = path;
    xml_ = newXml();
    layout_.reset();
    auto fail = [&](int line, std::string message) {
        if (error) *error = {line, std::move(message)};
        xml_ = newXml();
        return false;
    };
    if (TextProblem problem; findTextProblem(text, problem)) {
        std::string message = problem.message;
        const std::string declared = declaredEncoding(text);
        if (!declared.empty() && !equalsIgnoreCase(declared, "UTF-8") &&
            message.find("UTF-8") != std::string::npos)
            message += " (the file declares encoding=\"" + declared + "\"; Sinew reads UTF-8 only)";
        return fail(problem.line, message);
    }
    int line = 0;
    if (std::string bad; badCharacterReference(text, &line, &bad))
        return fail(line, "malformed XML: " + bad);
    const tinyxml2::XMLError rc = xml_->Parse(text.c_str(), text.size());
    if (rc != tinyxml2::XML_SUCCESS)
        return fail(xml_->ErrorLineNum(), "malformed XML: " + parseErrorText(*xml_, rc));
    // What tinyxml2 lets through and XML does not: an end tag with no element open (where
    // tinyxml2 stops reading without a word), text outside the root element, and a second
    // root element.
    if (std::string name; strayEndTag(text, &line, &name))
        return fail(line, "malformed XML: the end tag </" + name +
                              "> closes no open element; everything after it would be lost");
    for (const tinyxml2::XMLNode* n = xml_->FirstChild(); n; n = n->NextSibling())
        if (const tinyxml2::XMLText* t = n->ToText())
            if (std::string(t->Value()).find_first_not_of(" \t\r\n") != std::string::npos)
                return fail(
                    t->GetLineNum(),
                    "malformed XML: " + parseErrorText(*xml_, tinyxml2::XML_ERROR_PARSING_TEXT));
    if (const tinyxml2::XMLElement* first = xml_->FirstChildElement())
        if (const tinyxml2::XMLElement* second = first->NextSiblingElement())
            return fail(second->GetLineNum(),
                        std::string("malformed XML: a second top-level element <") +
                            second->Name() + "> after <" + first->Name() +
                            ">; a body file has one root element, <NeuromechanicFile>, that "
                            "holds everything");
    layout_ = makeSourceLayout(text, *xml_);
    return true;
}

std::string Document::toString() const {
    // tinyxml2 drops whitespace-only text between elements: the loaded text gives it back.
    if (layout_) return printWithLayout(*xml_, *layout_);
    // Indented output for a document that was not loaded from text.
    tinyxml2::XMLPrinter printer(nullptr, /*compact=*/false);
    xml_->Print(&printer);
    return std::string(printer.CStr(), printer.CStrSize() > 0 ? printer.CStrSize() - 1 : 0);
}

bool Document::saveFile(const std::string& path, std::string* error) const {
    return writeFileAtomically(path, toString(), error);
}

void Document::copyFrom(const Document& other) {
    xml_ = newXml();
    other.xml_->DeepCopy(xml_.get());
    path_ = other.path_;
    layout_ = other.layout_;
}

tinyxml2::XMLElement* Document::root() {
    auto* r = xml_->RootElement();
    return r && equalsIgnoreCase(r->Name(), "NeuromechanicFile") ? r : nullptr;
}
const tinyxml2::XMLElement* Document::root() const {
    auto* r = xml_->RootElement();
    return r && equalsIgnoreCase(r->Name(), "NeuromechanicFile") ? r : nullptr;
}

}  // namespace sinew::io
