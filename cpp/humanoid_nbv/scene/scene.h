#pragma once
// A scene: the object to model (one triangle mesh), the ground plane z = 0 (implicit) and known
// obstacle boxes (docs/design.md §7).
#include <string>
#include <vector>

#include "humanoid_nbv/core/obstacle.h"
#include "humanoid_nbv/scene/mesh.h"

namespace hnbv {

struct Scene {
  std::string name;
  TriangleMesh object;                 ///< world frame, m; standing on z = 0 for built-ins
  std::vector<ObstacleBox> obstacles;  ///< known environment (not part of the object)

  /// Throws std::invalid_argument unless the object is a valid non-empty mesh and every
  /// obstacle box is finite and non-empty.
  void validate() const;
  /// Bounds of the object only (obstacles excluded), m.
  Eigen::AlignedBox3d objectBounds() const { return object.bounds(); }
};

/// Built-in scenes, all centred on the origin in x, y and standing on z = 0. Faces sit 3 cm off
/// the 0.1 m and 0.05 m voxel lattices so that no face lies on a voxel boundary.
///  - "house": 8.06 × 6.06 m footprint (x ∈ [−4.03, 4.03], y ∈ [−3.03, 3.03]), 4.03 m walls of
///    0.2 m, a closed pitched-roof prism (ridge along x) up to z = 6.03 m whose underside is the
///    ceiling; a door 1.2 m wide × 2.2 m high in the front wall (y = −3.03, x ∈ [−0.6, 0.6]);
///    windows 1.0 × 1.0 m (sill at 1.2 m) in the front wall (x centred at ±2.5), the back wall
///    (±2.0) and the side walls (y ∈ [−0.5, 0.5]); an interior wall x ∈ [0.93, 1.13] from the
///    front wall to y = 1.0 (a 1.8 m passage at the back).
///  - "house_obstacle": the house plus one non-occluding obstacle (occludesView = false) on the
///    east side (+x): a low wall x ∈ [4.6, 6.2], y ∈ [−3.5, 3.5], z ∈ [0, 0.7] that keeps the
///    robot's feet off the strip 0.6–2.2 m east of the east façade, while cameras see through it.
///  - "sculpture": about 3 m high: a 2.46 × 2.46 × 0.23 m base, four 0.3 m square pillars at
///    (±0.83, ±0.83) up to z = 2.03, four semicircular arches (radius 0.83 m, 0.3 × 0.3 m section)
///    joining them (top at 3.01 m), a central column (radius 0.15 m) and a sphere (radius 0.4 m)
///    centred at z = 2.6.
///  - "small": an L-shaped object 0.8 × 0.6 × 1.03 m (a box with a half-length block on top),
///    for fast tests.
///  - "figure": a standing stick figure 1.73 m high, 0.88 m wide (hands at x = ±0.41 m): legs,
///    spine, arms and neck are cylinders of radius 3.5, 4, 3 and 2.5 cm, hips and shoulders bars
///    10 and 6 cm thick, a head sphere of radius 0.1 m — limbs thinner than a 0.1 m voxel.
///  - "bust": a compact statue 1.73 m high: a 0.54 m square pedestal 1.03 m high, chest and
///    shoulders 0.66 × 0.3 × 0.3 m with rounded shoulders, a neck of radius 7 cm, a head sphere
///    of radius 0.14 m centred at z = 1.58 m and a nose on the −y (front) side.
/// Throws std::invalid_argument listing the valid names for any other name.
Scene builtinScene(const std::string& name);
std::vector<std::string> builtinSceneNames();

}  // namespace hnbv
