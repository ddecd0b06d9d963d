#include "SourceLayout.h"

#include <cctype>
#include <cstring>
#include <vector>

namespace sinew::io {

namespace {

using tinyxml2::XMLElement;
using tinyxml2::XMLNode;

enum class Kind { Element, Text, Comment, Declaration, Unknown };

struct Scanned {
    Kind kind;
    std::string name;  // an element's
    SourceLayout::Span span;
};

bool blank(const std::string& s, std::size_t a, std::size_t b) {
    for (std::size_t i = a; i < b; ++i)
        if (!std::isspace(static_cast<unsigned char>(s[i]))) return false;
    return true;
}

// The nodes of the text in document order, as tinyxml2 makes them (whitespace-only text
// between tags is no node); false when the text is not what tinyxml2 just parsed.
bool scan(const std::string& t, std::vector<Scanned>& out) {
    const std::size_t n = t.size();
    std::size_t i = t.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    std::vector<std::size_t> open;  // indexes of open elements in out
    std::size_t previousEnd = i;
    auto add = [&](Kind kind, std::size_t start, std::size_t end, std::string name = {}) {
        Scanned s{kind, std::move(name), {}};
        s.span = {start, end, end, end, kind == Kind::Text ? start : previousEnd};
        out.push_back(std::move(s));
        previousEnd = end;
    };
    auto to = [&](const char* mark, std::size_t from) {
        const std::size_t at = t.find(mark, from);
        return at == std::string::npos ? at : at + std::strlen(mark);
    };
    while (i < n) {
        if (t[i] != '<') {
            std::size_t j = t.find('<', i);
            if (j == std::string::npos) j = n;
            if (!blank(t, i, j)) add(Kind::Text, i, j);
            i = j;
            continue;
        }
        std::size_t end;
        if (t.compare(i, 2, "<?") == 0) {
            if ((end = to("?>", i + 2)) == std::string::npos) return false;
            add(Kind::Declaration, i, end);
        } else if (t.compare(i, 4, "<!--") == 0) {
            if ((end = to("-->", i + 4)) == std::string::npos) return false;
            add(Kind::Comment, i, end);
        } else if (t.compare(i, 9, "<![CDATA[") == 0) {
            if ((end = to("]]>", i + 9)) == std::string::npos) return false;
            add(Kind::Text, i, end);
        } else if (t.compare(i, 2, "<!") == 0) {
            if ((end = to(">", i + 2)) == std::string::npos) return false;
            add(Kind::Unknown, i, end);
        } else if (t.compare(i, 2, "</") == 0) {
            if ((end = to(">", i + 2)) == std::string::npos || open.empty()) return false;
            SourceLayout::Span& s = out[open.back()].span;
            s.closeStart = i;
            s.end = end;
            open.pop_back();
            previousEnd = end;
        } else {
            std::size_t k = i + 1;  // to the start tag's '>', past quoted attribute values
            while (k < n && t[k] != '>') {
                if (t[k] == '"' || t[k] == '\'') {
                    k = t.find(t[k], k + 1);
                    if (k == std::string::npos) return false;
                }
                ++k;
            }
            if (k >= n) return false;
            std::size_t nameEnd = i + 1;
            while (nameEnd < k && !std::isspace(static_cast<unsigned char>(t[nameEnd])) &&
                   t[nameEnd] != '/')
                ++nameEnd;
            end = k + 1;
            add(Kind::Element, i, end, t.substr(i + 1, nameEnd - i - 1));
            if (t[k - 1] != '/') open.push_back(out.size() - 1);
        }
        i = end;
    }
    return open.empty();
}

Kind kindOf(const XMLNode* node) {
    if (node->ToElement()) return Kind::Element;
    if (node->ToText()) return Kind::Text;
    if (node->ToComment()) return Kind::Comment;
    if (node->ToDeclaration()) return Kind::Declaration;
    return Kind::Unknown;
}

bool match(const XMLNode* parent, const std::vector<Scanned>& scanned, std::size_t& next,
           SourceLayout& layout) {
    for (const XMLNode* c = parent->FirstChild(); c; c = c->NextSibling()) {
        if (next >= scanned.size()) return false;
        const Scanned& s = scanned[next++];
        if (s.kind != kindOf(c) || (c->ToElement() && s.name != c->Value())) return false;
        layout.spans[c] = s.span;
        if (!match(c, scanned, next, layout)) return false;
    }
    return true;
}

bool sameAttributes(const XMLElement* a, const XMLElement* b) {
    const tinyxml2::XMLAttribute *x = a->FirstAttribute(), *y = b->FirstAttribute();
    for (; x && y; x = x->Next(), y = y->Next())
        if (std::strcmp(x->Name(), y->Name()) != 0 || std::strcmp(x->Value(), y->Value()) != 0)
            return false;
    return !x && !y;
}

bool equalDeep(const XMLNode* a, const XMLNode* b) {
    if (kindOf(a) != kindOf(b) || std::strcmp(a->Value(), b->Value()) != 0) return false;
    if (a->ToText() && a->ToText()->CData() != b->ToText()->CData()) return false;
    if (a->ToElement() && !sameAttributes(a->ToElement(), b->ToElement())) return false;
    const XMLNode *x = a->FirstChild(), *y = b->FirstChild();
    for (; x && y; x = x->NextSibling(), y = y->NextSibling())
        if (!equalDeep(x, y)) return false;
    return !x && !y;
}

// Children of one parent are matched by tag and Name (comments by their text) in order.
std::string keyOf(const XMLNode* node) {
    if (const XMLElement* e = node->ToElement()) {
        const char* name = e->Attribute("Name");
        return std::string("e:") + e->Value() + "|" + (name ? name : "");
    }
    if (node->ToText()) return "t";
    return std::string("o:") + node->Value();
}

std::string escape(const char* s) {
    std::string out;
    for (; *s; ++s) switch (*s) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += *s;
        }
    return out;
}

std::string startTag(const XMLElement* e, bool empty) {
    std::string out = std::string("<") + e->Value();
    for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next())
        out += std::string(" ") + a->Name() + "=\"" + escape(a->Value()) + "\"";
    return out + (empty ? "/>" : ">");
}

std::string compact(const XMLNode* node) {
    tinyxml2::XMLPrinter printer(nullptr, /*compact=*/true);
    node->Accept(&printer);
    return std::string(printer.CStr(), printer.CStrSize() > 0 ? printer.CStrSize() - 1 : 0);
}

class Printer {
public:
    explicit Printer(const SourceLayout& layout) : layout_(layout), t_(layout.text) {}

    std::string document(const tinyxml2::XMLDocument& doc) {
        SourceLayout::Span whole;
        whole.openEnd = t_.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
        whole.start = whole.leadStart = 0;
        whole.closeStart = whole.end = t_.size();
        out_.assign(t_, 0, whole.openEnd);
        children(&doc, layout_.pristine.get(), whole, "");
        return std::move(out_);
    }

private:
    const SourceLayout::Span& span(const XMLNode* old) const { return layout_.spans.at(old); }
    std::string source(std::size_t a, std::size_t b) const { return t_.substr(a, b - a); }

    // The spaces a line holding `at` starts with ("" when it starts with anything else).
    std::string indentAt(std::size_t at) const {
        std::size_t b = t_.rfind('\n', at == 0 ? 0 : at - 1);
        b = b == std::string::npos ? 0 : b + 1;
        return blank(t_, b, at) ? source(b, at) : std::string();
    }

    void node(const XMLNode* cur, const XMLNode* old, const std::string& indent) {
        if (old && equalDeep(cur, old)) {
            const SourceLayout::Span& s = span(old);
            out_.append(t_, s.start, s.end - s.start);
            return;
        }
        const XMLElement* e = cur->ToElement();
        if (!e) {
            out_ += compact(cur);
            return;
        }
        if (!old || !old->ToElement() || std::strcmp(old->Value(), e->Value()) != 0) {
            fresh(e, indent);
            return;
        }
        const SourceLayout::Span& s = span(old);
        const bool selfClosing = s.closeStart == s.openEnd && s.end == s.openEnd;
        if (!e->FirstChild()) {
            out_ += startTag(e, true);
            return;
        }
        out_ += sameAttributes(e, old->ToElement()) && !selfClosing ? source(s.start, s.openEnd)
                                                                    : startTag(e, false);
        children(e, old, s, indentAt(s.start));
        out_ += selfClosing ? std::string("</") + e->Value() + ">" : source(s.closeStart, s.end);
    }

    // cur's children after its start tag, up to its end tag; old is the loaded element.
    void children(const XMLNode* cur, const XMLNode* old, const SourceLayout::Span& s,
                  const std::string& indent) {
        std::vector<const XMLNode*> olds;
        for (const XMLNode* c = old->FirstChild(); c; c = c->NextSibling()) olds.push_back(c);
        // New children are indented as the loaded ones were, else a level deeper.
        std::string lead = "\n" + indent + "    ";
        for (const XMLNode* c : olds) {
            const std::string l = source(span(c).leadStart, span(c).start);
            if (l.find('\n') != std::string::npos) {
                lead = l;
                break;
            }
        }
        std::size_t next = 0;
        const XMLNode* previous = nullptr;
        const XMLNode* lastOld = nullptr;
        for (const XMLNode* c = cur->FirstChild(); c; c = c->NextSibling()) {
            const XMLNode* o = nullptr;
            const std::string key = keyOf(c);
            for (std::size_t k = next; k < olds.size(); ++k)
                if (keyOf(olds[k]) == key) {
                    o = olds[k];
                    next = k + 1;
                    break;
                }
            // Whitespace next to text would become part of it.
            if (!c->ToText() && !(previous && previous->ToText()))
                out_ += o ? source(span(o).leadStart, span(o).start) : lead;
            node(c, o, (o ? indentAt(span(o).start) : lead.substr(lead.rfind('\n') + 1)));
            previous = c;
            if (o) lastOld = o;
        }
        if (previous && !previous->ToText()) {
            const std::size_t from = lastOld ? span(lastOld).end : s.openEnd;
            if (lastOld && lastOld == olds.back() && blank(t_, from, s.closeStart))
                out_ += source(from, s.closeStart);
            else out_ += "\n" + indent;  // the document's: a last newline
        }
    }

    // An element the file did not have, indented a level per depth.
    void fresh(const XMLElement* e, const std::string& indent) {
        if (!e->FirstChild()) {
            out_ += startTag(e, true);
            return;
        }
        out_ += startTag(e, false);
        const XMLNode* previous = nullptr;
        for (const XMLNode* c = e->FirstChild(); c; c = c->NextSibling()) {
            if (!c->ToText() && !(previous && previous->ToText())) out_ += "\n" + indent + "    ";
            if (c->ToElement()) fresh(c->ToElement(), indent + "    ");
            else out_ += compact(c);
            previous = c;
        }
        if (!previous->ToText()) out_ += "\n" + indent;
        out_ += std::string("</") + e->Value() + ">";
    }

    const SourceLayout& layout_;
    const std::string& t_;
    std::string out_;
};

}  // namespace

std::shared_ptr<const SourceLayout> makeSourceLayout(const std::string& text,
                                                     const tinyxml2::XMLDocument& parsed) {
    std::vector<Scanned> scanned;
    if (!scan(text, scanned)) return nullptr;
    auto layout = std::make_shared<SourceLayout>();
    layout->text = text;
    layout->pristine =
        std::make_unique<tinyxml2::XMLDocument>(parsed.ProcessEntities(), parsed.WhitespaceMode());
    parsed.DeepCopy(layout->pristine.get());
    std::size_t next = 0;
    if (!match(layout->pristine.get(), scanned, next, *layout) || next != scanned.size())
        return nullptr;
    return layout;
}

std::string printWithLayout(const tinyxml2::XMLDocument& doc, const SourceLayout& layout) {
    return Printer(layout).document(doc);
}

}  // namespace sinew::io
