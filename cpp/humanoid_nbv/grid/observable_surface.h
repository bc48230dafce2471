#pragma once
// The observable surface (docs/design.md §6, docs/run_log.md): the surface voxels of the ground
// truth that a camera meeting the NBV search's constraints could mark occupied — the
// denominator of the run's coverage_observable, measured without the robot.
#include <cstdint>
#include <vector>

#include "humanoid_nbv/core/options.h"
#include "humanoid_nbv/grid/ground_truth.h"
#include "humanoid_nbv/grid/snapshot.h"
#include "humanoid_nbv/scene/scene.h"
#include "humanoid_nbv/sensor/stereo.h"

namespace hnbv {

/// The camera constraints of the NBV search that bound where an observing camera may stand
/// (NbvParameters::cameraConstraints(): eq. 1-4's ranges and d_min). Heights in m (world z),
/// pitches in rad (positive looks down), dMin in m.
struct CameraConstraints {
  double zMin = 0.0, zMax = 0.0;
  double pitchMin = 0.0, pitchMax = 0.0;
  double dMin = 0.0;
  /// Throws std::invalid_argument unless finite, zMin ≤ zMax, pitchMin ≤ pitchMax, dMin ≥ 0.
  void validate() const;
};

/// Sampling of the camera space (see computeObservableSurface).
struct ObservableOptions {
  double positionSpacing = 1.0;  ///< m, xy lattice of camera positions
  int heights = 3;               ///< camera heights, evenly over [zMin, zMax] of the constraints
  double reach = 10.0;  ///< m, positions within the ROI grown by this in x, y (≤ maxRange)
  /// Target points per voxel: its centre, then the centres of its 8 octants (9 in all).
  int pointsPerVoxel = 9;
  static const OptionTable<ObservableOptions>& table();
  void validate() const;
};

/// Definition (exact): a surface voxel of `truth` is OBSERVABLE when, for at least one camera
/// position c of the lattice below, the sensor ray from c to one of the voxel's target points
/// (its centre or the centre of one of its octants) has its first hit in the scene (object,
/// occluding obstacles, ground; RayCaster) inside that voxel, with
///   - c on the xy lattice of spacing `positionSpacing` (aligned on the ROI's centre) over the
///     ROI grown by `reach`, at `heights` heights spread evenly over [zMin, zMax];
///   - c in free space: its distance to the nearest voxel intersected by the object (the
///     truth's intersected mask; outside the ROI an upper bound) and to every occluding or
///     non-occluding obstacle box at least d_min, and not inside the object's closed surface
///     (ground truth exterior, or outside the ROI);
///   - the hit's depth along the ray within [minRange, maxRange] of the stereo camera;
///   - the ray's elevation (positive down) within [pitchMin − vfov/2, pitchMax + vfov/2]: some
///     camera pitch in the NBV range puts it inside the image (the yaw is free, the roll 0).
/// (zMin, zMax, pitchMin, pitchMax and d_min from `constraints`.)
/// It is the set of voxels that a camera satisfying the NBV's constraints (eq. 1-4) could mark
/// occupied; the robot's reachability is not checked. Returns a C-order mask over the truth's
/// lattice (nx·ny·nz, 0/1). Cost: one ray per (position, unresolved voxel, target point);
/// voxels resolved by an earlier position are not cast again.
/// Throws std::invalid_argument on invalid options, camera or constraints.
std::vector<std::uint8_t> computeObservableSurface(const Scene& scene,
                                                   const SurfaceGroundTruth& truth,
                                                   const StereoCamera& camera,
                                                   const CameraConstraints& constraints,
                                                   const ObservableOptions& options = {});

/// Voxels that are set in `mask` (C-order over the snapshot's lattice, 0/1; e.g. the observable
/// surface) and OCCUPIED in `snapshot`: the numerator of coverage_observable. Throws
/// std::invalid_argument when the mask's size is not the snapshot's voxel count.
std::int64_t coveredCount(const std::vector<std::uint8_t>& mask, const GridSnapshot& snapshot);

}  // namespace hnbv
