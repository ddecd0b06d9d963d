#include "ElementValue.h"

#include "sinew/io/Document.h"

namespace sinew::gui {

namespace {

bool is(const tinyxml2::XMLElement* e, const char* tag) {
    return io::equalsIgnoreCase(e->Name(), tag);
}

bool parentIs(const tinyxml2::XMLElement* e, const char* tag) {
    const auto* p = e->Parent() ? e->Parent()->ToElement() : nullptr;
    return p && is(p, tag);
}

bool hasChildElements(const tinyxml2::XMLElement* e) { return e->FirstChildElement() != nullptr; }

}  // namespace

QString simplifiedText(const tinyxml2::XMLElement* e) {
    return QString::fromStdString(io::textOf(e)).simplified();
}

QString attributesText(const tinyxml2::XMLElement* e) {
    QStringList parts;
    for (const auto* a = e->FirstAttribute(); a; a = a->Next()) {
        if (io::equalsIgnoreCase(a->Name(), "Name")) continue;
        // & written as &amp;; single quotes around a value holding a double quote; &quot; when
        // it holds both: the text model::setAttributesFromText reads back.
        QString value = QString::fromUtf8(a->Value());
        value.replace('&', QStringLiteral("&amp;"));
        const bool both = value.contains('"') && value.contains('\'');
        if (both) value.replace('"', QStringLiteral("&quot;"));
        const QChar quote = !both && value.contains('"') ? QChar('\'') : QChar('"');
        parts << QStringLiteral("%1=%2%3%2").arg(QString::fromUtf8(a->Name()), quote, value);
    }
    return parts.join(' ');
}

QString elementLabel(const tinyxml2::XMLElement* e) {
    const QString tag = QString::fromUtf8(e->Name());
    const std::string name = io::nameOf(e);
    return name.empty() ? tag : QStringLiteral("%1 [%2]").arg(tag, QString::fromStdString(name));
}

ElementValue elementValue(const tinyxml2::XMLElement* e, const model::Model* model) {
    ElementValue v;
    v.text = simplifiedText(e);
    if (hasChildElements(e) && v.text.isEmpty()) return v;  // a container
    if (is(e, "EquilibrationType")) {
        v.kind = ValueKind::Choice;
        v.choices = {QStringLiteral("MinimumActivation"), QStringLiteral("MinimumForce"),
                     QStringLiteral("UserDefined")};
        return v;
    }
    if (is(e, "Integrator") && parentIs(e, "Parameters")) {
        v.kind = ValueKind::Choice;
        for (const auto& n : model::integratorNames()) v.choices << QString::fromStdString(n);
        return v;
    }
    if (model && is(e, "MotorNeuron") && parentIs(e, "Muscle")) {
        v.kind = ValueKind::Choice;
        for (const auto& n : model->neurons) v.choices << QString::fromStdString(n.name);
        return v;
    }
    if (model && parentIs(e, "FunctionReferences")) {
        v.kind = ValueKind::Choice;
        for (const auto& s : model->splines) v.choices << QString::fromStdString(s.name);
        return v;
    }
    const QString lower = v.text.toLower();
    if (is(e, "Locked") || lower == QLatin1String("true") || lower == QLatin1String("false")) {
        v.kind = ValueKind::Boolean;
        return v;
    }
    v.kind = ValueKind::Text;
    return v;
}

}  // namespace sinew::gui
