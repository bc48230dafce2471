#pragma once
// Volumetric information-gain metrics as the unknown term of f_e (issue 16): the metrics
// compared by Delmerico, Isler, Scaramuzza et al., "A comparison of volumetric information gain
// metrics for active 3D object reconstruction" (Autonomous Robots 2018; formulations from
// Isler et al., ICRA 2016), Vasquez-Gomez et al.'s area factor and Kriegel et al.'s entropy
// sum. Every formula, its source and where the public reference code departs from it:
// docs/information_gain.md. Summary (nats; P(x) the voxel's occupancy probability,
// GridSnapshot::probability; H(x) = −P ln P − (1 − P) ln(1 − P)):
//
// Rays. One ray per pixel centre of the render intrinsics, exactly the rays of the exact
// visibility counter (visibility_counter.h): depth t ∈ [near, far] along the optical axis,
// clipped to the snapshot box (outside it the environment is certain: P = 0 above the ground,
// so it neither attenuates nor carries entropy). A ray r visits, in traversal order
// (Amanatides–Woo; where it leaves a voxel through an edge or corner it steps x, then y,
// then z), the box voxels x_0, x_1, …, x_m it crosses, up to and including the first
// OCCUPIED voxel (the ray stops there, as OctoMap's castRay in the reference code).
// Visibility (the paper's): P_v(x_n) = Π_{i<n} (1 − P(x_i)).
//
//   OA  Σ_r Σ_n P_v(x_n) H(x_n)                                  occlusion aware
//   UV  Σ_r Σ_n P_v(x_n) [x_n unknown]                           unobserved voxel
//   RSV Σ_r [x_m occupied ∧ x_{m−1} unknown]                     rear side voxel (count)
//   RSE Σ_r [RSV ray] Σ_{n ∈ unknown run before x_m} P_v H       rear side entropy
//   PC  Σ_r Σ_n [x_n unknown] max(0, D − d_occ(x_n))             proximity count (m)
//   AE  (Σ_r Σ_n H(x_n)) / (Σ_r (m_r + 1))                       average entropy
//   VG  f(n_occ / N; α_o) + f(n_op / N; α_p)                     Vasquez-Gomez area factor
//   KR  Σ_r Σ_n H(x_n)                                           Kriegel's entropy sum
//
// d_occ(x): distance (m) between x's centre and the nearest OCCUPIED voxel centre of the box;
// D = GainOptions::proximityDistance. VG registers each ray at its first voxel that is
// occupied or "occplane" (unknown with an occupied voxel among its 26 neighbours): occplane →
// n_op; occupied → n_occ when the voxel before it is free (the first voxel of a ray has a free
// predecessor: the camera is in free space), else the ray counts in no class; no such voxel
// (or no voxel at all) → n_un; N = n_occ + n_op + n_un over every pixel's ray, and f is the
// area-factor cubic of information_gain.cpp (f(α) = 1, f(0) = f(1) = 0).
//
// Two implementations of the same definitions, both behind VisibilityCounter (through
// InformationGainCounter):
// - ReferenceGainEngine: exact; every ray stepped voxel by voxel, every term evaluated as
//   written above, P_v multiplied voxel by voxel, the neighbourhood quantities (d_occ,
//   occplane) searched in the snapshot around a voxel the first time a ray visits it.
// - FastGainEngine: the same rays and traversal decisions (the same crossing-parameter
//   expressions), but a ray crosses a run of k voxels with identical (state, P, d_occ
//   weight, occplane) — or only those of these a metric reads — in one step: a "forward cube"
//   per voxel and direction octant (the largest cube of one signature with the voxel as its
//   corner, by the 3-D largest-square recurrence) tells how far the ray may go, and the run's
//   terms are added in closed form (geometric series: Σ_{n<k} V τ^n = V (1 − τ^k) / (1 − τ),
//   τ = 1 − P). evaluate() gives all eight metrics from one traversal, value() one metric on
//   its own coarser layout. Where the CPU has AVX-512 (runtime dispatch; the library targets
//   baseline x86-64) the traversal runs eight rays per register (information_gain_simd.h),
//   with the scalar traversal's rays and decisions; setVectorised(false) gives the scalar one.
//   Agrees with the reference within rounding (tests: 1e-9 relative on the benchmark's 100
//   house poses, both traversals; identical counts).
//
// Thread model: an engine is immutable after construction except for scratch buffers, so one
// instance is used by one thread at a time (like every VisibilityCounter).
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "humanoid_nbv/render/visibility_counter.h"

namespace hnbv {

const char* toString(GainMetric metric);
/// Inverse of toString (case-insensitive): occlusion_aware, unobserved_voxel, rear_side_voxel,
/// rear_side_entropy, proximity_count, average_entropy, vasquez_gomez, kriegel; also the
/// abbreviations oa, uv, rsv, rse, pc, ae, vg, kr. std::invalid_argument listing them otherwise.
GainMetric gainMetricFromString(const std::string& name);
/// The eight metrics' names, in enum order.
std::vector<std::string> gainMetricNames();

/// Parameters of the metrics that have any.
struct GainOptions {
  /// D (m) of the proximity count: an unknown voxel at distance d < D from the nearest occupied
  /// voxel is worth D − d.
  double proximityDistance = 0.5;
  double vgOccupiedTarget = 0.2;  ///< α_o: the area factor's best fraction of occupied rays
  double vgOccplaneTarget = 0.8;  ///< α_p: ... and of occplane rays
  /// Throws std::invalid_argument naming the bad field (D > 0 finite, α in (0, 1)).
  void validate() const;
};

/// Vasquez-Gomez's area factor: the cubic f(x; α) with f(0) = 0, f(α) = 1 (a maximum), f(1) = 0
/// (Vasquez-Gomez, Sucar, Murrieta-Cid, 2014; as in the reference code).
double areaFactor(double x, double alpha);
/// H(p) in nats (0 at p = 0 or 1).
double binaryEntropy(double p);

/// Every metric of one view (one traversal gives all of them), plus VG's ray classes.
struct GainValues {
  std::array<double, 8> value{};  ///< indexed by GainMetric (0 … 7)
  std::int64_t vgOccupied = 0, vgOccplane = 0, vgUnobserved = 0;  ///< VG's n_occ, n_op, n_un
  std::int64_t voxelVisits = 0;  ///< Σ_r (m_r + 1): voxels visited by all rays (AE's divisor)
  /// Steps the traversal took (the reference: one per visit; the fast engine: one per run).
  std::int64_t traversalSteps = 0;
  double operator[](GainMetric m) const { return value[static_cast<std::size_t>(m)]; }
};

/// What both engines offer.
class GainEngine {
 public:
  virtual ~GainEngine();
  /// Every metric of one view.
  virtual GainValues evaluate(const CameraPose& pose) = 0;
  /// One metric of one view (what InformationGainCounter::count asks for): evaluate(pose)[metric]
  /// unless an engine has a faster way to the same value.
  virtual double value(const CameraPose& pose, GainMetric metric) { return evaluate(pose)[metric]; }
  virtual const char* implementationName() const = 0;  ///< "reference" or "fast"
};

/// The exact reference (see the file comment). The snapshot is copied.
class ReferenceGainEngine : public GainEngine {
 public:
  ReferenceGainEngine(const GridSnapshot& snapshot, const CameraIntrinsics& intrinsics,
                      const RenderOptions& options = {}, const GainOptions& gain = {});
  GainValues evaluate(const CameraPose& pose) override;
  const char* implementationName() const override { return "reference"; }

 private:
  GridSnapshot snapshot_;
  CameraIntrinsics intrinsics_;
  RenderOptions options_;
  GainOptions gain_;
  // Per-voxel results of the neighbourhood searches, filled when a ray first visits the voxel
  // (−2 / −1: not searched yet): squared voxel distance to the nearest occupied voxel (−1 for
  // none within reach) and the occplane flag.
  std::vector<long> nearest2_;
  std::vector<std::int8_t> occplane_;
};

/// The fast path (see the file comment). Its per-voxel tables (a *layout*: signature and
/// homogeneous radius per voxel) are built on first use, one layout per set of quantities a
/// metric reads: evaluate() uses the full one (state, P, proximity weight, occplane: every
/// metric exact); value(pose, metric) a coarser one with only what that metric reads —
/// (state, P) for OA, UV, RSE, AE and KR, the state for RSV, (occupied, proximity weight of the
/// unknown voxels: free and zero-weight unknown voxels share a signature) for PC, (state,
/// occplane) for VG — so its homogeneous regions are larger and its rays take fewer steps, for
/// the same value up to rounding. The snapshot is copied.
class FastGainEngine : public GainEngine {
 public:
  FastGainEngine(const GridSnapshot& snapshot, const CameraIntrinsics& intrinsics,
                 const RenderOptions& options = {}, const GainOptions& gain = {});
  ~FastGainEngine() override;
  GainValues evaluate(const CameraPose& pose) override;
  double value(const CameraPose& pose, GainMetric metric) override;
  const char* implementationName() const override { return "fast"; }

  /// Builds the layout `metric` uses (GainMetric::None: evaluate()'s full one) now rather than
  /// at its first use; returns the seconds it took (0 when it was already built).
  double prepare(GainMetric metric = GainMetric::None);
  /// Distinct voxel signatures of that layout (builds it).
  std::size_t signatureCount(GainMetric metric = GainMetric::None);
  /// Mean over the box's voxels and the 8 direction octants of that layout's forward cube edge
  /// − 1 (how far a run reaches; builds it).
  double meanReach(GainMetric metric = GainMetric::None);
  /// Traversal steps of value(pose, metric) (one per run; builds the layout): for benchmarks.
  std::int64_t steps(const CameraPose& pose, GainMetric metric);

  /// Whether this build and CPU have the vectorised traversal (AVX-512 F/DQ/VL: eight rays per
  /// register, information_gain_simd.h). Runtime dispatch: the library targets baseline x86-64.
  static bool vectorisedAvailable();
  /// On by default where available; off: the scalar traversal (the same rays and decisions;
  /// sums equal up to the order of summation, counts identical; tests compare them).
  void setVectorised(bool on);
  bool vectorised() const { return vectorised_; }
  /// Whether value(pose, metric) runs vectorised: on, and that layout has ≤ 256 signatures
  /// (the scalar traversal otherwise). Builds it.
  bool vectorisedFor(GainMetric metric = GainMetric::None);

  /// Per-signature constants (public for the .cpp's traversal helper).
  struct Signature {
    std::uint8_t cls = 0;  // bit 0 unknown, bit 1 occupied, bit 2 occplane
    double p = 0.0, entropy = 0.0, transmit = 1.0, logTransmit = 0.0, proximity = 0.0;
    double invP = 0.0;  // 1 / p (0 when p = 0)
  };
  struct Layout;

 private:
  GridSnapshot snapshot_;
  CameraIntrinsics intrinsics_;
  RenderOptions options_;
  GainOptions gain_;
  // Neighbourhood tables, stamped from the occupied voxels on first need (PC, VG, the full
  // layout): occplane flag and squared voxel distance to the nearest occupied voxel.
  std::vector<std::uint8_t> occplane_;
  std::vector<long> nearest2_;
  std::array<std::unique_ptr<Layout>, 5> layouts_;
  bool vectorised_ = false;
  std::vector<double> pixelA_, pixelB_;  // pixel-centre ray coordinates (vectorised set-up)
  const Layout& layout(int kind);
  // Every metric of the pose through layout `kind`; the vectorised traversal computes only
  // `metric`'s sums (and the counts) unless it is None.
  GainValues run(int kind, const CameraPose& pose, GainMetric metric = GainMetric::None);
  void stampNeighbourhood();
};

/// Which engine an InformationGainCounter uses.
enum class GainImplementation { Reference, Fast };
const char* toString(GainImplementation implementation);
/// "reference" or "fast" (std::invalid_argument otherwise).
GainImplementation gainImplementationFromString(const std::string& name);

/// A VisibilityCounter whose count() also holds one information-gain metric (counts.gain,
/// counts.gainMetric): N_uv, the unknown pixels and the landmark pixels come from the inner
/// visibility backend (any of makeVisibilityCounter's), the gain from the engine. So f_e's
/// unknown term can be any metric (NbvParameters::criterion) and every tool that takes a
/// counter takes this one unchanged.
class InformationGainCounter : public VisibilityCounter {
 public:
  InformationGainCounter(std::unique_ptr<VisibilityCounter> inner,
                         std::unique_ptr<GainEngine> engine, GainMetric metric);
  VisibilityCounts count(const CameraPose& pose) override;
  /// "<inner>+<metric>/<implementation>", e.g. "osmesa+occlusion_aware/fast".
  const char* backendName() const override { return name_.c_str(); }
  IdImage renderIds(const CameraPose& pose) override { return inner_->renderIds(pose); }
  std::vector<std::int64_t> visibleUnknownIds(const CameraPose& pose) override {
    return inner_->visibleUnknownIds(pose);
  }
  const VoxelIds& voxelIds() const override { return inner_->voxelIds(); }

  GainMetric metric() const { return metric_; }
  /// Every metric at `pose` (one traversal; no visibility render).
  GainValues gains(const CameraPose& pose) { return engine_->evaluate(pose); }
  VisibilityCounter& inner() { return *inner_; }
  GainEngine& engine() { return *engine_; }

 private:
  std::unique_ptr<VisibilityCounter> inner_;
  std::unique_ptr<GainEngine> engine_;
  GainMetric metric_;
  std::string name_;
};

/// An InformationGainCounter: `backend` as makeVisibilityCounter's (N_uv and landmarks), the
/// engine of `implementation` on the same snapshot, intrinsics and options. std::invalid_argument
/// for GainMetric::None or bad options.
std::unique_ptr<InformationGainCounter> makeGainCounter(
    GainMetric metric, const std::string& backend, const GridSnapshot& snapshot,
    const std::vector<Landmark>& landmarks, const CameraIntrinsics& intrinsics,
    const RenderOptions& options = {}, GainImplementation implementation = GainImplementation::Fast,
    const GainOptions& gain = {});

}  // namespace hnbv
