#include "sinew/io/Document.h"

#include "sinew/io/AtomicFile.h"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <strings.h>

namespace sinew::io {

namespace {
constexpr std::uintmax_t kMaxFileBytes = 256u * 1024u * 1024u;

// tinyxml2's error in the user's words ("Error=XML_ERROR_PARSING_TEXT ErrorID=8 ..." is the
// parser's), with the element or text it names when it names one. The line is reported apart.
std::string plainXmlError(tinyxml2::XMLError rc, const char* detailText) {
    std::string detail = detailText ? detailText : "";
    const auto colon = detail.find(": ");  // "Error=... Line number=3: XMLElement name=Mass"
    detail = colon == std::string::npos ? std::string() : detail.substr(colon + 2);
    std::string what;
    switch (rc) {
        case tinyxml2::XML_ERROR_PARSING_ELEMENT: what = "a tag is not closed or is malformed"; break;
        case tinyxml2::XML_ERROR_PARSING_ATTRIBUTE: what = "an attribute is not written name=\"value\""; break;
        case tinyxml2::XML_ERROR_PARSING_TEXT:
            what = "the text of an element is not closed by its end tag (or holds a stray '<')";
            break;
        case tinyxml2::XML_ERROR_PARSING_CDATA: what = "a <![CDATA[ section is not closed"; break;
        case tinyxml2::XML_ERROR_PARSING_COMMENT: what = "a comment <!-- is not closed by -->"; break;
        case tinyxml2::XML_ERROR_PARSING_DECLARATION: what = "the <?xml ...?> declaration is malformed"; break;
        case tinyxml2::XML_ERROR_PARSING_UNKNOWN: what = "a <!...> tag is malformed"; break;
        case tinyxml2::XML_ERROR_EMPTY_DOCUMENT: what = "the file holds no XML element (is it empty?)"; break;
        case tinyxml2::XML_ERROR_MISMATCHED_ELEMENT: what = "an end tag does not match the element it closes"; break;
        default: what = "the file is not well-formed XML (a stray '<' or '&', or a tag left open?)"; break;
    }
    if (detail.rfind("XMLElement name=", 0) == 0) what += " (<" + detail.substr(16) + ">)";
    else if (detail.rfind("XMLText value=", 0) == 0) what += " (near \"" + detail.substr(14, 40) + "\")";
    return what;
}

std::unique_ptr<tinyxml2::XMLDocument> newXml() {
    // Whitespace preserved so that text values (matrices of numbers) come back unchanged.
    return std::make_unique<tinyxml2::XMLDocument>(true, tinyxml2::PRESERVE_WHITESPACE);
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
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        if (error) *error = {0, std::string("cannot open file: ") + std::strerror(errno)};
        return false;
    }
    if (S_ISDIR(st.st_mode)) {
        if (error) *error = {0, "is a directory, not a body file"};
        return false;
    }
    if (static_cast<std::uintmax_t>(st.st_size) > kMaxFileBytes) {
        if (error) *error = {0, "file is larger than 256 MiB; refusing to load it"};
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        if (error) *error = {0, std::string("cannot open file: ") + std::strerror(errno)};
        return false;
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    return loadString(ss.str(), path, error);
}

bool Document::loadString(const std::string& text, const std::string& path, LoadError* error) {
    path_ = path;
    xml_ = newXml();
    if (text.find('\0') != std::string::npos) {
        if (error) *error = {1, "not an XML text file (contains NUL bytes)"};
        return false;
    }
    const tinyxml2::XMLError rc = xml_->Parse(text.c_str(), text.size());
    if (rc != tinyxml2::XML_SUCCESS) {
        if (error) {
            error->line = xml_->ErrorLineNum();
            std::string msg = "malformed XML: " + plainXmlError(rc, xml_->ErrorStr());
            if (rc == tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED)
                msg = "malformed XML: elements nested deeper than " +
                      std::to_string(TINYXML2_MAX_ELEMENT_DEPTH) + " levels";
            error->message = msg;
        }
        xml_ = newXml();
        return false;
    }
    return true;
}

std::string Document::toString() const {
    // Indented output: tinyxml2 drops whitespace-only text between elements, so a
    // re-indented layout is what a save can give; it is stable from one save to the next.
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
