#pragma once
// Every parameter of the next-best-view step (paper §II-B to §II-E, docs/design.md §3-§4): the
// weights and shapes of the terms of f_e (eq. 13) and the settings of the NEWUOA search.
//
// Units: metres and radians throughout; "scaled units" are the optimiser's variables
// u = (pose − start) / scale with scale = positionScale (m) for x, y, z and angleScale (rad) for
// θx, θy, θz, so that one trust-region radius fits both kinds of variable.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "humanoid_nbv/core/options.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/grid/observable_surface.h"

namespace hnbv {

/// What "unknown visible" means in −λn·N_uv: the paper's count, the earlier pixel count, or one
/// of the field's volumetric information-gain metrics (render/information_gain.h,
/// docs/information_gain.md; in the order of GainMetric, value = 2 + the GainMetric). A metric
/// criterion needs a counter that computes it (makeGainCounter, or the modeling session and
/// studies, which make one from the criterion).
enum class NbvCriterion {
  UnknownVoxels,    ///< distinct unknown voxels visible (this paper, the default)
  UnknownPixels,    ///< pixels showing an unknown voxel (the earlier surface criterion, [2])
  OcclusionAware,   ///< OA (Delmerico et al. 2018)
  UnobservedVoxel,  ///< UV
  RearSideVoxel,    ///< RSV
  RearSideEntropy,  ///< RSE
  ProximityCount,   ///< PC
  AverageEntropy,   ///< AE
  VasquezGomez,     ///< VG (Vasquez-Gomez's area factor)
  Kriegel,          ///< Kriegel et al.'s entropy sum
};
constexpr int kCriterionCount = 10;

/// The local method driving each run of the search (all through the same entry point).
enum class NbvMethod {
  NEWUOA,          ///< NLopt LN_NEWUOA, the paper's method (default)
  BOBYQA,          ///< NLopt LN_BOBYQA (unbounded here: same trust-region family)
  COBYLA,          ///< NLopt LN_COBYLA (linear models)
  NelderMead,      ///< NLopt LN_NELDERMEAD
  Sbplx,           ///< NLopt LN_SBPLX (Subplex)
  RandomSampling,  ///< uniform seeded samples around the current pose, same evaluation budget
};

const char* toString(NbvCriterion criterion);
const char* toString(NbvMethod method);
/// Inverse of toString (case-insensitive); throws std::invalid_argument listing the choices.
NbvCriterion criterionFromString(const std::string& name);
NbvMethod methodFromString(const std::string& name);

struct NbvParameters {
  // --- weights of eq. 13 -------------------------------------------------------------------
  // N_uv is a count (hundreds to thousands of voxels on the house at 0.1 m), the constraint
  // terms are squared normalised violations of order 1: the penalty weights are set so that a
  // violation of one normalising scale costs as much as 1000 unknown voxels; K_l ≤ 1 while
  // lv ≤ 0, so losing every landmark costs up to λl = 100 voxels. At 1000 (until issue 13) the
  // term kept the first views of a compact object on the side already seen: a whole statue
  // shows only 500-800 unknown voxels at 0.1 m, so a view of its far side, which sees none of
  // the landmarks, lost to a small step beside the current pose (bust, view 0: the ring's best
  // candidate N_uv 571, f_e +429; the pick N_uv 99, f_e −100). At 100 the term still decides
  // between views of similar gain (on the house a good view sees 2000-3000 unknown voxels).
  // The paper's figures (presets/figures.toml) keep 1000.
  double lambdaZ = 1000.0;  ///< λz: weight of K_Cz (height range, eq. 1)
  double lambdaX = 1000.0;  ///< λx: weight of K_Θx (roll range, eq. 3)
  double lambdaY = 1000.0;  ///< λy: weight of K_Θy (pitch range, eq. 4)
  double lambdaD = 1000.0;  ///< λd: weight of K_d (minimum distance, eq. 2)
  double lambdaL = 100.0;   ///< λl: weight of K_l (landmarks, eq. 10-11)
  double lambdaF = 1000.0;  ///< λf: weight of K_f (forbidden poses, eq. 12)
  double lambdaN = 1.0;     ///< λn: weight of N_uv (or of the unknown pixels)
  /// λp: smoothing, not in the paper (0 gives eq. 13 exactly): f_e also subtracts λp × the
  /// unknown pixel count in the voxel criterion. N_uv is piecewise constant over wide plateaus
  /// (a voxel more appears only at a few poses); the pixel count grows steadily as the unknown
  /// fills more of the image, which gives the local methods a slope towards those poses.
  double lambdaP = 0.0;

  // --- ranges of eq. 1, 3, 4 and their normalising scales -----------------------------------
  // HRP-2 (about 1.54 m tall): the head camera reaches about 1.0 m (crouching) to 1.6 m;
  // roll is kept small; pitch (positive looks down) from the neck and chest joints.
  double zMin = 1.0;        ///< C_zmin, m
  double zMax = 1.6;        ///< C_zmax, m
  double zScale = 0.1;      ///< s_z: K_Cz = (violation / s_z)², m
  double rollMin = -0.1;    ///< Θ_cxmin, rad
  double rollMax = 0.1;     ///< Θ_cxmax, rad
  double rollScale = 0.1;   ///< s_x, rad
  double pitchMin = -0.4;   ///< Θ_cymin, rad (looking up)
  double pitchMax = 0.8;    ///< Θ_cymax, rad (looking down)
  double pitchScale = 0.1;  ///< s_y, rad

  // --- minimum distance (eq. 2) --------------------------------------------------------------
  double dMin = 0.7;  ///< d_min, m: closest a non-free voxel may be for stereo matching

  // --- landmarks (eq. 7-11) -------------------------------------------------------------------
  double beta = 10.0;  ///< β: slope of the normal sigmoid ln_i (eq. 8)
  double phi = 0.3;    ///< φ: ln_i = ½ where C_view·N_i = −φ (≈ 73° off the normal)
  /// η: reward per landmark beyond Nlm_min (eq. 10): λl·η = 1 voxel. With 10 landmarks picked
  /// per view, hundreds are in sight late in a run; at 0.01 (10 voxels each) the reward led the
  /// search to known, landmark-rich poses with no unknown voxels (issue 7: the house run
  /// stopped on low_gain at 78 %).
  double eta = 0.001;
  double nlmMin = 3.0;  ///< Nlm_min (eq. 9, 11), > 0
  // pmin_i (Landmark::minPixels) is compared with pv_i as it stands: both must be in the
  // visibility counter's pixels (pick landmarks with its render intrinsics).

  // --- forbidden poses (eq. 12) ---------------------------------------------------------------
  /// δ: sensitivity, 1/(m + rad); exp(−δ·D_fp). At 2, after a failed posture the search moves
  /// about 0.5 m or rad away instead of 0.2 (δ = 5), so that repeated attempts do not all land
  /// by the same wall (house_obstacle, seed 1: δ = 5 stopped on posture_failed at view 42,
  /// δ = 2 completed in 59 views with 3 failures).
  double delta = 2.0;

  NbvCriterion criterion = NbvCriterion::UnknownVoxels;

  // --- search (§II-E) -------------------------------------------------------------------------
  NbvMethod method = NbvMethod::NEWUOA;
  /// BOBYQA only (issue 20, opt-in): bound its runs by the box of eq. 1, 3, 4 on height, roll
  /// and pitch (the start clamped into it) instead of leaving every variable free.
  bool bobyqaBounds = false;
  double positionScale = 1.0;  ///< m per scaled unit
  double angleScale = 0.5;     ///< rad per scaled unit
  double initialRadius = 1.0;  ///< initial trust radius / simplex step, scaled units (1 m, 0.5 rad)
  /// Final radius (NLopt xtol_abs), scaled units (5 cm, 25 mrad): N_uv is piecewise constant,
  /// smaller radii spend evaluations on plateaus (see BENCHMARKS.md, nbv_step).
  double finalRadius = 0.05;
  double functionTolerance = 1e-6;  ///< NLopt ftol_abs on f_e (absolute; 0 disables)
  int maxEvaluationsPerRun = 150;   ///< NLopt maxeval of one local run
  int maxRestarts = 1;  ///< runs per start after the first, restarting from the last optimum
  double positionAgreement = 0.05;  ///< two successive runs agree: every |Δx,y,z| ≤ this, m
  double angleAgreement = 0.025;    ///< ... and every wrapped |Δθ| ≤ this, rad
  /// Starting poses: offsets (dx, dy, dz, dθx, dθy, dθz) added to the current camera pose, the
  /// position offset expressed in the current camera's yaw frame (dx along the horizontal view
  /// direction, dy to its left, dz up). Default: the current pose, 2 m forward and back, and a
  /// quarter turn (1.57 rad) left and right.
  std::vector<Vector6d> startOffsets = defaultStartOffsets();
  // Random sampling (method RandomSampling): uniform x, y within ± radius of the current
  // position, z in [zMin, zMax], θx, θy in their ranges, θz in [−π, π).
  int randomSamples = 2000;           ///< evaluation budget of random sampling
  double randomPositionRadius = 3.0;  ///< m
  std::uint64_t seed = 1;             ///< random sampling seed

  /// The default pattern (5 starts): zero, ±2 m along the view, ±1.57 rad of yaw.
  static std::vector<Vector6d> defaultStartOffsets();

  /// The field table (core/options.h): names, units, ranges, docs; defaults are the member
  /// initialisers above. Drives validation, equality, repr, dict/TOML and the Python binding.
  static const OptionTable<NbvParameters>& table();
  /// Throws std::invalid_argument naming the first bad field ("nbv.z_scale must be > 0, ...":
  /// non-finite, out of range, z_min > z_max, final_radius > initial_radius, no start, ...).
  void validate() const;
  bool operator==(const NbvParameters& other) const;
  bool operator!=(const NbvParameters& other) const { return !(*this == other); }
  std::string toString() const;
  /// Where a camera may stand under eq. 1-4 and d_min: [zMin, zMax], [pitchMin, pitchMax], dMin
  /// (the camera space of the observable surface, grid/observable_surface.h).
  CameraConstraints cameraConstraints() const { return {zMin, zMax, pitchMin, pitchMax, dMin}; }
};

}  // namespace hnbv
