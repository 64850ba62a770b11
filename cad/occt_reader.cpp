#include "cad/occt_reader.h"

#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Reader.hxx>
#include <IGESData_IGESEntity.hxx>
#include <IGESData_IGESModel.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_ErrorHandler.hxx>
#include <Standard_Failure.hxx>
#include <StepData_StepModel.hxx>
#include <StepRepr_RepresentationItem.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <XSControl_TransferReader.hxx>
#include <XSControl_WorkSession.hxx>
#include <tbb/parallel_for.h>

#include <filesystem>
#include <memory>
#include <mutex>

#include "cad/occt_face.h"
#include "cad/tessellation.h"
#include "common/logging.h"
#include "common/stopwatch.h"

namespace cadinspect {
namespace {

// OpenCASCADE's data-exchange settings (Interface_Static) and default messenger are global:
// one reader at a time.
std::mutex& OcctMutex() {
  static std::mutex mutex;
  return mutex;
}

// Sends OpenCASCADE's messages to our log (its default printer writes to stdout).
class LogPrinter : public Message_Printer {
 protected:
  void send(const TCollection_AsciiString& text, const Message_Gravity gravity) const override {
    if (gravity >= Message_Fail) {
      CI_LOG(kWarning) << "OpenCASCADE: " << text.ToCString();
    } else {
      CI_LOG(kDebug) << "OpenCASCADE: " << text.ToCString();
    }
  }
};

// Replaces the default messenger's printers while it lives.
class QuietMessenger {
 public:
  QuietMessenger() : saved_(Message::DefaultMessenger()->Printers()) {
    Message_SequenceOfPrinters& printers = Message::DefaultMessenger()->ChangePrinters();
    printers.Clear();
    printers.Append(new LogPrinter);
  }
  ~QuietMessenger() { Message::DefaultMessenger()->ChangePrinters() = saved_; }

 private:
  Message_SequenceOfPrinters saved_;
};

struct FaceSource {
  int id = 0;
  std::string name;
};

std::string Trimmed(const Handle(TCollection_HAsciiString)& text) {
  if (text.IsNull()) return "";
  std::string s = text->ToCString();
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

// The file entity each face came from, in face order.
std::vector<FaceSource> FaceSources(const XSControl_Reader& reader, const TopoDS_Shape& shape,
                                    OcctFormat format) {
  std::vector<FaceSource> sources;
  const Handle(XSControl_TransferReader) transfer = reader.WS()->TransferReader();
  const Handle(Interface_InterfaceModel) model = reader.WS()->Model();
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
    FaceSource source;
    // Mode 1 also matches the face under another location (an instanced body).
    const Handle(Standard_Transient) entity = transfer->EntityFromShapeResult(ex.Current(), 1);
    if (!entity.IsNull()) {
      if (format == OcctFormat::kIges) {
        const auto iges = Handle(IGESData_IGESEntity)::DownCast(entity);
        const auto iges_model = Handle(IGESData_IGESModel)::DownCast(model);
        if (!iges.IsNull() && !iges_model.IsNull()) {
          source.id = iges_model->DNum(iges);
          if (iges->HasName()) source.name = Trimmed(iges->NameValue());
        }
      } else {
        const auto step_model = Handle(StepData_StepModel)::DownCast(model);
        if (!step_model.IsNull()) source.id = step_model->IdentLabel(entity);
        const auto item = Handle(StepRepr_RepresentationItem)::DownCast(entity);
        if (!item.IsNull()) source.name = Trimmed(item->Name());
      }
    }
    sources.push_back(std::move(source));
  }
  return sources;
}

std::string FaceLabel(const Face& face, const std::string& format) {
  std::string label = "face " + std::to_string(face.id);
  if (face.source_id > 0)
    label += format == "iges" ? " (IGES DE " + std::to_string(face.source_id) + ")"
                              : " (STEP #" + std::to_string(face.source_id) + ")";
  return label;
}

Status Fail(CadReadSummary* s, Status status) {
  s->termination = status.code() == StatusCode::kCancelled ? CadReadTermination::kCancelled
                                                           : CadReadTermination::kFailed;
  s->message = status.message();
  return status;
}

// Tessellates shape and converts its faces; sources may be empty.
Status BuildModel(const TopoDS_Shape& shape, const std::vector<FaceSource>& sources,
                  const CadReadOptions& options, CadModel* model, CadReadSummary* s,
                  Progress& progress) {
  const std::string& where = model->path.empty() ? std::string("shape") : model->path;
  int num_faces = 0;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) ++num_faces;
  s->num_faces = num_faces;
  if (num_faces == 0)
    return Fail(s, Status::InvalidInput(where + ": the model has no faces (only curves, points "
                                                "or unsupported entities)"));

  progress.Update("tessellation", 0.0);
  TessellationOptions tessellation;
  tessellation.chord_tolerance_mm = options.chord_tolerance_mm;
  tessellation.angular_tolerance_deg = options.angular_tolerance_deg;
  TessellationSummary tess;
  Status status = TessellateShape(shape, tessellation, &model->mesh, &tess);
  s->tessellate_seconds = tess.seconds;
  if (!status.ok()) return Fail(s, Status(status.code(), where + ": " + status.message()));
  model->chord_tolerance_mm = tess.chord_tolerance_mm;
  s->chord_tolerance_mm = tess.chord_tolerance_mm;
  s->num_triangles = model->mesh.num_triangles();
  for (int id : tess.faces_without_triangles)
    s->warnings.push_back("face " + std::to_string(id) + ": no triangles (not meshable)");
  if (progress.IsCancelled()) return Fail(s, Status::Cancelled(where + ": cancelled"));

  const SteadyTime start = SteadyNow();
  std::vector<TopoDS_Face> occt_faces;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next())
    occt_faces.push_back(TopoDS::Face(ex.Current()));
  model->faces.assign(occt_faces.size(), Face{});
  std::vector<UvMap> maps(occt_faces.size());
  std::vector<std::vector<std::string>> warnings(occt_faces.size());
  // Trims are sampled four times finer than the mesh: an inside/outside decision near an edge
  // should not be limited by the tessellation's chord.
  const double trim_chord_mm = tess.chord_tolerance_mm / 4.0;
  progress.Update("faces", 0.0);
  tbb::parallel_for(size_t{0}, occt_faces.size(), [&](size_t k) {
    OCC_CATCH_SIGNALS  // an access violation on this worker becomes a Standard_Failure for the caller
    if (progress.IsCancelled()) return;
    Face& face = model->faces[k];
    face.id = static_cast<int>(k) + 1;
    if (k < sources.size()) {
      face.source_id = sources[k].id;
      face.name = sources[k].name;
    }
    ConvertFace(occt_faces[k], trim_chord_mm, &face, &maps[k], &warnings[k]);
  });
  if (progress.IsCancelled()) return Fail(s, Status::Cancelled(where + ": cancelled"));
  for (const Face& face : model->faces) {
    const std::string label = FaceLabel(face, model->format);
    for (const std::string& w : warnings[static_cast<size_t>(face.id - 1)])
      s->warnings.push_back(label + ": " + w);
    if (face.occt_surface) ++s->opencascade_faces;
    if (!face.unsupported_reason.empty()) {
      ++s->unsupported_faces;
      s->warnings.push_back(label + ": unsupported: " + face.unsupported_reason);
    }
  }
  // Tessellation (u, v) are OpenCASCADE parameters; the NURBS may be parametrised otherwise.
  Mesh& mesh = model->mesh;
  std::vector<int> vertex_face(mesh.vertices.size(), 0);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) vertex_face[mesh.triangles[t][c]] = mesh.triangle_face_id[t];
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const int id = vertex_face[v];
    if (id <= 0) continue;
    Face& face = model->faces[static_cast<size_t>(id - 1)];
    // The box of the face's mesh vertices: they lie on the face, so it is inside the exact box
    // by at most the chord tolerance (an exact optimal box costs seconds on B-spline faces).
    face.bbox.extend(mesh.vertices[v]);
    if (!maps[static_cast<size_t>(id - 1)].identity())
      mesh.vertex_uv[v] = maps[static_cast<size_t>(id - 1)](mesh.vertex_uv[v]);
  }
  s->convert_seconds = SecondsSince(start);
  progress.Update("faces", 1.0);

  if (s->unsupported_faces == num_faces)
    return Fail(s, Status::InvalidInput(where + ": none of the " + std::to_string(num_faces) +
                                        " faces is usable (" + s->warnings.back() + ")"));
  s->termination =
      s->unsupported_faces > 0 ? CadReadTermination::kPartial : CadReadTermination::kSuccess;
  s->message = std::to_string(num_faces) + " faces";
  if (s->unsupported_faces > 0)
    s->message += ", " + std::to_string(s->unsupported_faces) + " unsupported";
  return Status::Ok();
}

}  // namespace

Status CadModelFromShape(const TopoDS_Shape& shape, const CadReadOptions& options,
                         CadModel* model, CadReadSummary* summary, Progress* progress) {
  CadReadSummary local;
  CadReadSummary& s = summary ? *summary : local;
  s = CadReadSummary{};
  s.format = model->format;
  std::string error;
  if (!options.Check(&error)) return Fail(&s, Status::InvalidArgument(error));
  model->faces.clear();
  model->mesh = Mesh{};
  try {
    OCC_CATCH_SIGNALS
    return BuildModel(shape, {}, options, model, &s, progress ? *progress : NullProgress());
  } catch (const Standard_Failure& e) {
    return Fail(&s, Status::InvalidInput(std::string("OpenCASCADE failed: ") + e.GetMessageString()));
  } catch (const std::exception& e) {
    return Fail(&s, Status::Internal(std::string("shape conversion failed: ") + e.what()));
  }
}

Status ReadOcctFile(const std::string& path, OcctFormat format, const CadReadOptions& options,
                    CadModel* model, CadReadSummary* summary, Progress* progress) {
  CadReadSummary local;
  CadReadSummary& s = summary ? *summary : local;
  s = CadReadSummary{};
  *model = CadModel{};
  model->path = path;
  model->format = format == OcctFormat::kIges ? "iges" : "step";
  s.format = model->format;
  const char* kind = format == OcctFormat::kIges ? "IGES" : "STEP";
  std::string error;
  if (!options.Check(&error)) return Fail(&s, Status::InvalidArgument(error));
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return Fail(&s, Status::InvalidInput(path + ": no such file"));
  Progress& p = progress ? *progress : NullProgress();

  std::lock_guard<std::mutex> lock(OcctMutex());
  QuietMessenger quiet;
  try {
    // With OpenCASCADE's signal handlers installed (cad/cad_read_child.h), an access violation
    // while reading jumps here and is rethrown as a Standard_Failure.
    OCC_CATCH_SIGNALS
    const SteadyTime start = SteadyNow();
    p.Update("reading " + std::string(kind), 0.0);
    // Whatever unit the file declares, coordinates come out in millimetres.
    Interface_Static::SetCVal("xstep.cascade.unit", "MM");
    std::unique_ptr<XSControl_Reader> reader;
    if (format == OcctFormat::kIges) reader = std::make_unique<IGESControl_Reader>();
    else reader = std::make_unique<STEPControl_Reader>();
    const IFSelect_ReturnStatus read = reader->ReadFile(path.c_str());
    if (read != IFSelect_RetDone)
      return Fail(&s, Status::InvalidInput(path + ": not a readable " + kind +
                                           " file (malformed or truncated)"));
    if (reader->NbRootsForTransfer() == 0)
      return Fail(&s, Status::InvalidInput(path + ": the " + kind +
                                           " file holds no transferable entity"));
    reader->TransferRoots();
    const TopoDS_Shape shape = reader->OneShape();
    s.read_seconds = SecondsSince(start);
    if (shape.IsNull())
      return Fail(&s, Status::InvalidInput(path + ": no geometry could be transferred from the " +
                                           kind + " file"));
    const std::vector<FaceSource> sources = FaceSources(*reader, shape, format);
    return BuildModel(shape, sources, options, model, &s, p);
  } catch (const Standard_Failure& e) {
    return Fail(&s, Status::InvalidInput(path + ": OpenCASCADE failed reading the " + kind +
                                         " file: " + e.GetMessageString()));
  } catch (const std::exception& e) {
    return Fail(&s, Status::Internal(path + ": reading the " + std::string(kind) +
                                     " file failed: " + e.what()));
  }
}

}  // namespace cadinspect
