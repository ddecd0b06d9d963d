#include "ElementValue.h"

#include <QObject>

#include "sinew/io/Document.h"
#include "sinew/model/Vocabulary.h"

namespace sinew::gui {

namespace {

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

QString shapeType(const tinyxml2::XMLElement* e) {
    const char* type = io::attribute(e, "Type");
    if (!type) type = io::attribute(e, "Parent");  // the original's spelling
    return type ? QString::fromUtf8(type) : QString();
}

QString perturbationSummary(const tinyxml2::XMLElement* e) {
    const QString type =
        QString::fromUtf8(io::attribute(e, "Type") ? io::attribute(e, "Type") : "");
    QString where;
    if (type.compare(QLatin1String("Motion"), Qt::CaseInsensitive) == 0) {
        if (const auto* dof = io::firstChild(e, "DegreeOfFreedom"))
            where = QObject::tr(" of %1").arg(simplifiedText(dof));
    } else {
        const auto* point = io::firstChild(e, "ApplicationPoint");
        const char* body = point ? io::attribute(point, "Parent") : nullptr;
        if (!body) body = io::attribute(e, "Parent");
        if (body) where = QObject::tr(" on %1").arg(QString::fromUtf8(body));
    }
    QStringList shapes;
    for (const auto* sp : io::children(e, "ShapeParameters")) shapes << shapeType(sp);
    return QStringLiteral("%1%2: %3").arg(type, where, shapes.join(QStringLiteral(" + ")));
}

QString elementLabel(const tinyxml2::XMLElement* e) {
    const QString tag = QString::fromUtf8(e->Name());
    if (isPerturbationShape(e)) return QStringLiteral("%1 [%2]").arg(tag, shapeType(e));
    const std::string name = io::nameOf(e);
    return name.empty() ? tag : QStringLiteral("%1 [%2]").arg(tag, QString::fromStdString(name));
}

bool isPerturbationShape(const tinyxml2::XMLElement* e) {
    const auto* parent = e && e->Parent() ? e->Parent()->ToElement() : nullptr;
    return parent && io::equalsIgnoreCase(e->Name(), "ShapeParameters") &&
           io::equalsIgnoreCase(parent->Name(), "Perturbation");
}

ElementValue elementValue(const tinyxml2::XMLElement* e, const model::Model* model) {
    ElementValue v;
    if (io::equalsIgnoreCase(e->Name(), "Perturbation")) {  // a summary, edited below it
        v.text = perturbationSummary(e);
        return v;
    }
    v.text = simplifiedText(e);
    const auto* parent = e->Parent() ? e->Parent()->ToElement() : nullptr;
    const model::ElementSpec* spec = model::findElement(parent ? parent->Name() : "", e->Name());
    if (!spec) {
        // Not in the vocabulary: a container, or free text (a boolean when it reads as one).
        if (hasChildElements(e) && v.text.isEmpty()) return v;
        const QString lower = v.text.toLower();
        v.kind = lower == QLatin1String("true") || lower == QLatin1String("false")
                     ? ValueKind::Boolean
                     : ValueKind::Text;
        return v;
    }
    switch (spec->content) {
        case model::Content::Boolean: v.kind = ValueKind::Boolean; return v;
        case model::Content::Choice:
            v.kind = ValueKind::Choice;
            for (const auto c : spec->choices)
                v.choices << QString::fromUtf8(c.data(), static_cast<int>(c.size()));
            return v;
        case model::Content::Reference:
            // The names a reference may take, when the model compiled.
            if (!model) break;
            v.kind = ValueKind::Choice;
            if (spec->refers == model::Refers::Neuron)
                for (const auto& n : model->neurons) v.choices << QString::fromStdString(n.name);
            else if (spec->refers == model::Refers::Spline)
                for (const auto& s : model->splines) v.choices << QString::fromStdString(s.name);
            else if (spec->refers == model::Refers::Body ||
                     spec->refers == model::Refers::BodyOrGround)
                for (const auto& b : model->bodies) v.choices << QString::fromStdString(b.name);
            return v;
        case model::Content::Numbers: v.kind = ValueKind::Text; return v;
        default: break;
    }
    v.kind = hasChildElements(e) && v.text.isEmpty() ? ValueKind::None : ValueKind::Text;
    return v;
}

}  // namespace sinew::gui
