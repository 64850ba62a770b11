// RunRegistration on a CadModel: the tessellation for the robust stages, the exact NURBS for
// the final refinement.
#include "cad/cad_model.h"
#include "registration/registration.h"
#include "registration/surface_model.h"

namespace cadinspect {

RegistrationSummary RunRegistration(const RegistrationOptions& options, const CadModel& model,
                                    const MeshIndex& index, const CadProjector* projector,
                                    const Scan& scan, Progress* progress,
                                    const RigidTransform& initial_cad_from_scan) {
  const std::unique_ptr<SurfaceModel> coarse = MakeMeshSurface(index);
  std::unique_ptr<SurfaceModel> fine;
  if (projector && options.use_exact_surface) fine = MakeExactSurface(*projector);
  return RunRegistration(options, *coarse, fine.get(), scan, progress, initial_cad_from_scan);
}

}  // namespace cadinspect
