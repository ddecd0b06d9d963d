#pragma once
// A simulation's samples as a table, and its two file forms, shared by the CLI and the GUI:
//  - CSV: a header row of column names, then one row per sample, comma separated.
//  - .nmco: the body file (the Document) plus a <Dynamic> element
//        <Dynamic>
//          <Columns>time link1rz ... link1rz_velocity ... M1_force ... M1_activation ...</Columns>
//          <Samples>
//            0 0.349 ...
//            0.01 0.348 ...
//          </Samples>
//        </Dynamic>
//    Columns are whitespace-separated names, Samples whitespace-separated numbers, one
//    row per line (readers reshape by the column count, so line breaks are optional).
// Columns, in order: time; every DOF position (column = DOF name, state order); every DOF
// velocity (<dof>_velocity); every muscle force (<muscle>_force, N); every muscle
// activation (<muscle>_activation); every neuron output (<neuron>_output); every
// perturbation's shape value (<perturbation>_value: N, N m, m or rad); and, only when the
// GUI's mouse push acted in some sample (pushColumns), its magnitude (mouse_push_value, N),
// force (mouse_push_fx, _fy, _fz: N, global) and point (mouse_push_x, _y, _z: m, global),
// zeros where it did not act.
#include <string>
#include <vector>

#include "sinew/dynamics/Simulator.h"
#include "sinew/io/Document.h"
#include "sinew/model/Model.h"

namespace sinew::dynamics {

struct Recording {
    std::vector<std::string> columns;
    std::vector<std::vector<double>> rows;  // each rows[i].size() == columns.size()

    // Index of a column by name (case-insensitive), -1 when absent.
    int column(const std::string& name) const;
};

std::vector<std::string> recordingColumns(const model::Model& model);
// The mouse push's columns, in order (left out when the model has a column of that name).
const std::vector<std::string>& pushColumns();
Recording makeRecording(const model::Model& model, const std::vector<Sample>& samples);
// The samples a Recording holds, for `model` (the inverse of makeRecording). Columns are
// matched by name, ignoring case, so their order does not matter and extra columns are
// ignored; the neuron outputs or the perturbation values may be missing (older
// recordings: then the samples have none of them); the mouse push's columns are read when
// all of them are there (else no sample has a push). False with a message when a column the model
// needs is missing, a value is not a number or the times do not increase.
[[nodiscard]] bool samplesFromRecording(const model::Model& model, const Recording& rec,
                                        std::vector<Sample>& out, std::string* error);

// Numbers are written in their shortest round-trip form, so reading gives the same doubles.
std::string toCsv(const Recording& rec);
[[nodiscard]] bool writeCsv(const std::string& path, const Recording& rec, std::string* error);
[[nodiscard]] bool parseCsv(const std::string& text, Recording& out, std::string* error);
[[nodiscard]] bool readCsv(const std::string& path, Recording& out, std::string* error);

// Replaces every <Dynamic> element of doc's root with one holding rec.
void setDynamic(io::Document& doc, const Recording& rec);
// Reads the <Dynamic> element; false with a message when absent or malformed.
[[nodiscard]] bool readDynamic(const io::Document& doc, Recording& out, std::string* error);
// Writes doc plus rec as <Dynamic> to path (atomically, via Document::saveFile); doc itself
// is left as it was.
[[nodiscard]] bool saveNmco(const io::Document& doc, const Recording& rec, const std::string& path,
                            std::string* error);

}  // namespace sinew::dynamics
