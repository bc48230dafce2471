#pragma once
// Internal: the fast gain engine's vectorised traversal (FastGainEngine, issue 16): eight rays
// at a time in the lanes of AVX-512 registers, compiled in its own translation unit
// (information_gain_avx512.cpp, built with -mavx512f -mavx512dq -mavx512vl -ffp-contract=off)
// and called only where the CPU has those instructions (gainAvx512Available()); everywhere
// else, and when it is switched off, the scalar traversal of information_gain.cpp runs.
//
// Plain data only (no inline function, no standard-library template): nothing compiled with
// the AVX-512 flags can be shared with, or picked by the linker for, the baseline code.
//
// Same rays and decisions as the scalar traversal: the per-ray set-up is startRay's, term by
// term (the same IEEE operations in the same order, no fused multiply-add), the runs use the
// same crossing-parameter expressions t_a(j) = t_a(0) + j·Δt_a and the same tie rules, and a
// run's crossing counts are the unique counts those comparisons define. Only the order in
// which the rays' terms are summed differs (per lane, then across the lanes), so sums agree
// with the scalar traversal up to rounding and counts are identical.
#include <cstddef>
#include <cstdint>

namespace hnbv::detail {

/// One view: the pixel rays' set-up inputs (as forEachPixelRay / startRay see them).
struct GainSimdView {
  double eye[3];       ///< lattice units
  double rotation[9];  ///< head → world, row-major: rotation[3 * i + k] = R(i, k)
  double invResolution, nearPlane, farPlane;
  int dims[3];
  int width, height;
  const double* pixelA;  ///< per pixel (u + v · width): −(u + 0.5 − c_x) / f_x
  const double* pixelB;  ///< per pixel: −(v + 0.5 − c_y) / f_y
};

/// One layout of the fast engine, as the traversal reads it.
struct GainSimdLayout {
  /// Per octant o and voxel v (C order), at [o · voxels + v]: the forward-cube edge | the
  /// signature << 8; 2 elements of padding after the 8 octants.
  const std::uint16_t* packed;
  std::int64_t voxels;  ///< voxels of the box
  int signatures;       ///< table size (≤ 256; powers has a row per signature)
  const double* cls;    ///< per signature: 0 free, 1 unknown, 5 unknown occplane, 2 occupied
  const double* entropy;
  const double* invP;       ///< 1 / P (0 when P = 0)
  const double* proximity;  ///< PC's weight
  const double* powers;     ///< τ^k, row per signature, maxRun columns
  int maxRun;
};

/// The per-view sums (counts as doubles: exact integers). Value-initialise it (`{}`).
struct GainSimdSums {
  double oa, uv, rse, pc, kr;
  double rsv, visits, vgOcc, vgOp, vgUn, runs;
};

/// What a traversal computes (bits): P_v and its weighted sums (OA, UV, RSE), the entropy
/// sums (OA, RSE, AE, KR), the rear-side flags (RSV, RSE), the proximity sum (PC), VG's ray
/// classes. The visit and run counts are always computed.
enum : unsigned {
  kGainNeedVisibility = 1,
  kGainNeedEntropy = 2,
  kGainNeedRear = 4,
  kGainNeedProximity = 8,
  kGainNeedClasses = 16,
  kGainNeedAll = 31
};

/// Whether this CPU runs gainTraverseAvx512 (AVX-512 F, DQ and VL), and this build has it.
bool gainAvx512Available();
/// Every pixel ray of `view` through `layout`; adds into `sums` those that `needs` asks for
/// (the others stay 0). Only where gainAvx512Available().
void gainTraverseAvx512(const GainSimdView& view, const GainSimdLayout& layout, unsigned needs,
                        GainSimdSums& sums);

}  // namespace hnbv::detail
