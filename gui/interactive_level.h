#pragma once
// The scene's interactive level of detail: what the viewer draws while the view moves, so that
// a frame of a million points and a 100 k-triangle CAD model stays under 100 ms on a software
// renderer (llvmpipe transforms vertices on one thread). At rest the scene
// draws everything at full resolution.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

class vtkPolyData;  // VTK; the headers stay in the .cpp

namespace cadinspect {

// Points drawn while moving, at most.
inline constexpr size_t kInteractivePoints = 60000;
// CAD meshes with more triangles than this are decimated for the moving view.
inline constexpr size_t kInteractiveCadMinTriangles = 30000;
// Bins along the longest side of the CAD bounding box for the decimation (cubic bins).
inline constexpr int kInteractiveCadDivisions = 80;
// Fixed seed: the subset is the same on every run.
inline constexpr uint64_t kInteractiveSubsetSeed = 0x5eed9;

// `count` indices out of [0, points.size()) (all of them when there are not more), increasing
// and distinct, chosen uniformly at random with kInteractiveSubsetSeed. The points with the
// smallest and largest x, y and z are always included (the result may then hold up to 6 more
// than count), so the subset has the bounding box of the whole set and the camera clipping
// range VTK computes while the view moves stays valid at rest.
std::vector<size_t> InteractiveSubset(const std::vector<Eigen::Vector3d>& points, size_t count);

// Decimates a CAD triangle mesh by quadric vertex clustering (Lindstrom 2000) on cubic bins,
// kInteractiveCadDivisions along the longest side, into `out`; the integer cell array
// "face_id" of `cad` is carried over. Leaves `out` empty when `cad` has no more than
// kInteractiveCadMinTriangles triangles (it is then drawn as it is while moving).
void DecimateForInteraction(vtkPolyData* cad, vtkPolyData* out);

// The moving CAD mesh when face `selected_face` (> 0) is highlighted: the decimated cells of
// the other faces plus the selected face's cells at full resolution from `cad`, so that even
// a small face keeps its highlight while the view moves. selected_face 0: a copy of
// `decimated`. Cells carry "face_id".
void WithFullResolutionFace(vtkPolyData* decimated, vtkPolyData* cad, int selected_face, vtkPolyData* out);

}  // namespace cadinspect
