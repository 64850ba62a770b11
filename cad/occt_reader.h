#pragma once
// IGES and STEP models through OpenCASCADE 7.6 (IGESControl_Reader, STEPControl_Reader).
//
// Face ids are 1-based in the order TopExp_Explorer(shape, TopAbs_FACE) visits the
// transferred shape's faces; a face met twice (shared by two shells) gets two ids. Each face
// records its source entity (IGES directory-entry number of the 510/144/143/128 entity, STEP
// #id of the ADVANCED_FACE) and its name when the file has one. Coordinates are in mm whatever
// the file's unit ("xstep.cascade.unit" = MM).

#include <string>

#include "cad/cad_model.h"
#include "cad/cad_reader.h"
#include "common/progress.h"
#include "common/status.h"

class TopoDS_Shape;  // OpenCASCADE; the header stays out of ours

namespace cadinspect {

enum class OcctFormat { kIges, kStep };

// Reads an IGES or STEP file into model (faces, NURBS, trims, tessellation). Messages name the
// file; kInvalidInput when the file cannot be parsed or no usable face remains.
Status ReadOcctFile(const std::string& path, OcctFormat format, const CadReadOptions& options,
                    CadModel* model, CadReadSummary* summary, Progress* progress = nullptr);

// The same conversion for a shape built in memory (tests, generated parts): no source ids or
// names; model->path and model->format are left as the caller sets them.
Status CadModelFromShape(const TopoDS_Shape& shape, const CadReadOptions& options,
                         CadModel* model, CadReadSummary* summary, Progress* progress = nullptr);

}  // namespace cadinspect
