#include "humanoid_nbv/render/information_gain.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/render/information_gain_simd.h"
#include "humanoid_nbv/render/view_geometry.h"

namespace hnbv {

namespace {

constexpr const char* kNames[8] = {"occlusion_aware",   "unobserved_voxel", "rear_side_voxel",
                                   "rear_side_entropy", "proximity_count",  "average_entropy",
                                   "vasquez_gomez",     "kriegel"};
constexpr const char* kShort[8] = {"oa", "uv", "rsv", "rse", "pc", "ae", "vg", "kr"};
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

/// One ray's traversal state, shared by both engines so that they take the same decisions:
/// the voxel v, and per axis the crossing parameters t_a(j) = tFirst[a] + j·tDelta[a] of its
/// j-th voxel boundary (j counts the crossings made so far on that axis). Both engines compare
/// exactly these expressions, so they visit the same voxels in the same order.
struct RayWalk {
  Eigen::Vector3i v;
  int step[3];
  double tFirst[3], tDelta[3];
  double perUnit[3];  // 1 / tDelta (0 along an axis the ray does not move on)
  long j[3] = {0, 0, 0};
  double t1;

  double tAt(int a, long jj) const { return step[a] == 0 ? kInf : tFirst[a] + jj * tDelta[a]; }
  /// The axis of the next crossing (ties: x before y before z, as the exact visibility counter).
  int nextAxis() const {
    int a = 0;
    if (tAt(1, j[1]) < tAt(a, j[a])) a = 1;
    if (tAt(2, j[2]) < tAt(a, j[a])) a = 2;
    return a;
  }
  /// Steps into the next voxel; false when the ray ends (beyond t1 or out of the box).
  bool advance(const Eigen::Vector3i& n) {
    const int a = nextAxis();
    if (tAt(a, j[a]) > t1) return false;
    v[a] += step[a];
    if (v[a] < 0 || v[a] >= n[a]) return false;
    ++j[a];
    return true;
  }
};

/// Starts the ray eye + t·d (lattice units, t = depth in m) in the box of `n` voxels: clipped to
/// t ∈ [tNear, tFar] and to the box; false when nothing of it is inside. The exact visibility
/// counter's clipping and start voxel (detail::clipToBox), with one division per axis: every
/// crossing parameter is a product with the reciprocal 1 / d_a (the vectorised set-up,
/// information_gain_avx512.cpp, computes the same products).
bool startRay(const Eigen::Vector3d& eye, const Eigen::Vector3d& d, const Eigen::Vector3i& n,
              double tNear, double tFar, RayWalk& r) {
  double inv[3] = {0.0, 0.0, 0.0};
  double tEnter = -kInf, tExit = kInf;
  int enterAxis = -1;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (eye[a] < 0.0 || eye[a] > n[a]) return false;
      continue;
    }
    inv[a] = 1.0 / d[a];
    double t1 = (0.0 - eye[a]) * inv[a], t2 = (n[a] - eye[a]) * inv[a];
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > tEnter) {
      tEnter = t1;
      enterAxis = a;
    }
    tExit = std::min(tExit, t2);
  }
  if (!(tEnter <= tExit)) return false;
  const double t0 = std::max(tNear, tEnter);
  r.t1 = std::min(tFar, tExit);
  if (!(t0 < r.t1)) return false;
  const Eigen::Vector3d p = eye + t0 * d;
  for (int a = 0; a < 3; ++a) {
    r.v[a] = std::min(std::max(static_cast<int>(std::floor(p[a])), 0), n[a] - 1);
    r.step[a] = d[a] > 0 ? 1 : (d[a] < 0 ? -1 : 0);
  }
  if (tEnter > tNear) r.v[enterAxis] = r.step[enterAxis] > 0 ? 0 : n[enterAxis] - 1;
  for (int a = 0; a < 3; ++a) {
    if (r.step[a] == 0) {
      r.tFirst[a] = r.tDelta[a] = kInf;
      r.perUnit[a] = 0.0;
    } else {
      r.tDelta[a] = std::abs(inv[a]);
      r.perUnit[a] = std::abs(d[a]);
      r.tFirst[a] = ((r.step[a] > 0 ? r.v[a] + 1 : r.v[a]) - eye[a]) * inv[a];
    }
    r.j[a] = 0;
  }
  return true;
}

/// Calls ray(eye, direction, tNear, tFar) for every pixel centre, or voidRay() for every pixel
/// when the box is out of the view's depth range.
template <typename Ray, typename VoidRay>
void forEachPixelRay(const Eigen::Vector3d& origin, double resolution, const Eigen::Vector3i& dims,
                     const CameraIntrinsics& k, const RenderOptions& options,
                     const CameraPose& pose, Ray ray, VoidRay voidRay) {
  const detail::ViewGeometry view =
      detail::makeViewGeometry(origin, resolution, dims, pose, options);
  const double inv = 1.0 / resolution;
  for (int v = 0; v < k.height; ++v) {
    const double b = -(v + 0.5 - k.cy) / k.fy;
    for (int u = 0; u < k.width; ++u) {
      if (view.empty) {
        voidRay();
        continue;
      }
      const double a = -(u + 0.5 - k.cx) / k.fx;
      ray(view.eye, view.direction(a, b, inv), view.nearPlane, view.farPlane);
    }
  }
}

/// The per-view sums both engines fill, and the metrics computed from them.
struct Sums {
  double oa = 0, uv = 0, rse = 0, pc = 0, kr = 0;
  std::int64_t rsv = 0, visits = 0, vgOcc = 0, vgOp = 0, vgUn = 0;
  std::int64_t runs = 0;  // traversal steps (the reference: one per voxel visit)

  GainValues values(const GainOptions& g) const {
    GainValues out;
    auto set = [&](GainMetric m, double x) { out.value[static_cast<std::size_t>(m)] = x; };
    set(GainMetric::OcclusionAware, oa);
    set(GainMetric::UnobservedVoxel, uv);
    set(GainMetric::RearSideVoxel, static_cast<double>(rsv));
    set(GainMetric::RearSideEntropy, rse);
    set(GainMetric::ProximityCount, pc);
    set(GainMetric::AverageEntropy, visits > 0 ? kr / static_cast<double>(visits) : 0.0);
    const std::int64_t n = vgOcc + vgOp + vgUn;
    set(GainMetric::VasquezGomez, n > 0
                                      ? areaFactor(double(vgOcc) / double(n), g.vgOccupiedTarget) +
                                            areaFactor(double(vgOp) / double(n), g.vgOccplaneTarget)
                                      : 0.0);
    set(GainMetric::Kriegel, kr);
    out.vgOccupied = vgOcc;
    out.vgOccplane = vgOp;
    out.vgUnobserved = vgUn;
    out.voxelVisits = visits;
    out.traversalSteps = runs;
    return out;
  }
};

/// The proximity weight max(0, D − r·√d²) for an integer squared voxel distance d² (the same
/// expression in both engines); 0 when d² < 0 (no occupied voxel within reach).
double proximityWeight(long d2, double resolution, double dMax) {
  if (d2 < 0) return 0.0;
  const double d = resolution * std::sqrt(static_cast<double>(d2));
  return d < dMax ? dMax - d : 0.0;
}

int reachOf(double dMax, double resolution) {
  return static_cast<int>(std::floor(dMax / resolution)) + 1;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

const char* toString(GainMetric metric) {
  const int i = static_cast<int>(metric);
  return i >= 0 && i < 8 ? kNames[i] : "none";
}

GainMetric gainMetricFromString(const std::string& name) {
  const std::string n = lower(name);
  for (int i = 0; i < 8; ++i)
    if (n == kNames[i] || n == kShort[i]) return static_cast<GainMetric>(i);
  std::string all;
  for (int i = 0; i < 8; ++i) all += concat(i ? ", " : "", kNames[i], " (", kShort[i], ")");
  throw std::invalid_argument(
      concat("unknown information-gain metric '", name, "': valid names are ", all));
}

std::vector<std::string> gainMetricNames() { return {std::begin(kNames), std::end(kNames)}; }

void GainOptions::validate() const {
  requireArg(std::isfinite(proximityDistance) && proximityDistance > 0,
             "gain option proximity_distance must be > 0 m, got ", proximityDistance);
  requireArg(std::isfinite(vgOccupiedTarget) && vgOccupiedTarget > 0 && vgOccupiedTarget < 1,
             "gain option vg_occupied_target must be in (0, 1), got ", vgOccupiedTarget);
  requireArg(std::isfinite(vgOccplaneTarget) && vgOccplaneTarget > 0 && vgOccplaneTarget < 1,
             "gain option vg_occplane_target must be in (0, 1), got ", vgOccplaneTarget);
}

double areaFactor(double x, double alpha) {
  // Vasquez-Gomez et al. 2014: f(x) = −2x³/α³ + 3x²/α² up to α, then the cubic through
  // (α, 1) and (1, 0) with zero slope at α: (−2x³ + (3α+3)x² − 6αx + 3α − 1) / (α − 1)³.
  if (x <= alpha) {
    const double a3 = alpha * alpha * alpha;
    return -2.0 * x * x * x / a3 + 3.0 * x * x / (alpha * alpha);
  }
  const double m = alpha - 1.0, m3 = m * m * m;
  return (-2.0 * x * x * x + (3.0 * alpha + 3.0) * x * x - 6.0 * alpha * x + 3.0 * alpha - 1.0) /
         m3;
}

double binaryEntropy(double p) {
  double h = 0.0;
  if (p > 0.0) h -= p * std::log(p);
  if (p < 1.0) h -= (1.0 - p) * std::log1p(-p);
  return h;
}

GainEngine::~GainEngine() = default;

// --- reference --------------------------------------------------------------------------------

ReferenceGainEngine::ReferenceGainEngine(const GridSnapshot& snapshot,
                                         const CameraIntrinsics& intrinsics,
                                         const RenderOptions& options, const GainOptions& gain)
    : snapshot_(snapshot),
      options_(options),
      gain_(gain),
      nearest2_(static_cast<std::size_t>(snapshot.size()), -2),
      occplane_(static_cast<std::size_t>(snapshot.size()), -1) {
  options.validate();
  gain.validate();
  intrinsics_ = options.renderIntrinsics(intrinsics);
}

GainValues ReferenceGainEngine::evaluate(const CameraPose& pose) {
  const GridSnapshot& s = snapshot_;
  const Eigen::Vector3i n = s.dims();
  const double r = s.resolution(), dMax = gain_.proximityDistance;
  const int reach = reachOf(dMax, r);
  // d_occ by direct search of the cube around the voxel: squared voxel distance to the
  // nearest occupied voxel of the box, −1 if none within reach.
  auto nearestOccupied2 = [&](const Eigen::Vector3i& v) {
    long& best = nearest2_[static_cast<std::size_t>(s.index(v.x(), v.y(), v.z()))];
    if (best != -2) return best;
    best = -1;
    for (int a = -reach; a <= reach; ++a)
      for (int b = -reach; b <= reach; ++b)
        for (int c = -reach; c <= reach; ++c) {
          const int i = v.x() + a, j = v.y() + b, k = v.z() + c;
          if (!s.contains(i, j, k) || s.state(i, j, k) != VoxelState::Occupied) continue;
          const long d2 = long(a) * a + long(b) * b + long(c) * c;
          if (best < 0 || d2 < best) best = d2;
        }
    return best;
  };
  auto occplane = [&](const Eigen::Vector3i& v) {
    std::int8_t& flag = occplane_[static_cast<std::size_t>(s.index(v.x(), v.y(), v.z()))];
    if (flag >= 0) return flag == 1;
    flag = 0;
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b)
        for (int c = -1; c <= 1; ++c) {
          if (a == 0 && b == 0 && c == 0) continue;
          const int i = v.x() + a, j = v.y() + b, k = v.z() + c;
          if (s.contains(i, j, k) && s.state(i, j, k) == VoxelState::Occupied) flag = 1;
        }
    return flag == 1;
  };

  Sums sum;
  forEachPixelRay(
      s.origin(), r, n, intrinsics_, options_, pose,
      [&](const Eigen::Vector3d& eye, const Eigen::Vector3d& d, double tNear, double tFar) {
        RayWalk w;
        if (!startRay(eye, d, n, tNear, tFar, w)) {
          ++sum.vgUn;
          return;
        }
        double visibility = 1.0, rseRun = 0.0;  // P_v of the current voxel; RSE's unknown run
        bool prevUnknown = false, prevFree = true, registered = false;
        for (;;) {
          const VoxelState state = s.state(w.v.x(), w.v.y(), w.v.z());
          const double p = s.probability(w.v.x(), w.v.y(), w.v.z());
          const double h = binaryEntropy(p);
          ++sum.visits;
          ++sum.runs;
          sum.kr += h;
          sum.oa += visibility * h;
          if (state == VoxelState::Unknown) {
            sum.uv += visibility;
            rseRun += visibility * h;
            sum.pc += proximityWeight(nearestOccupied2(w.v), r, dMax);
            if (!registered && occplane(w.v)) {
              ++sum.vgOp;
              registered = true;
            }
          } else if (state == VoxelState::Occupied) {
            if (prevUnknown) {
              ++sum.rsv;
              sum.rse += rseRun;
            }
            if (!registered) {
              if (prevFree) ++sum.vgOcc;
              registered = true;
            }
            break;  // the ray stops at the first occupied voxel
          } else {
            rseRun = 0.0;
          }
          prevUnknown = state == VoxelState::Unknown;
          prevFree = state == VoxelState::Free;
          visibility *= 1.0 - p;
          if (!w.advance(n)) break;
        }
        if (!registered) ++sum.vgUn;
      },
      [&] { ++sum.vgUn; });
  return sum.values(gain_);
}

// --- fast -------------------------------------------------------------------------------------

struct FastGainEngine::Layout {
  std::vector<Signature> table;
  // Per voxel (C-order): signature id, when < 2^16 of them (2 elements of padding after the
  // voxels: the vectorised traversal gathers 4 bytes at a time) ...
  std::vector<std::uint16_t> id16;
  std::vector<std::uint32_t> id32;  // ... otherwise
  /// Per direction octant o (bit 2: the ray steps −x, bit 1: −y, bit 0: −z; an axis it does
  /// not move on counts as +) and voxel v, at forward[o · voxels + v]: the edge s ≤ 255 of the
  /// largest cube of one signature with v as its corner extending along the octant (its voxels
  /// v + (a·sx, b·sy, c·sz), 0 ≤ a, b, c < s; voxels outside the box do not limit it). 4 bytes
  /// of padding after the 8 octants.
  std::vector<std::uint8_t> forward;
  /// For the vectorised traversal, when there are ≤ 256 signatures: edge | signature << 8 at
  /// [o · voxels + v] (one gather per step instead of two), 2 elements of padding; else empty.
  std::vector<std::uint16_t> packed;
  std::int64_t voxels = 0;
  static constexpr std::size_t kMaxRun = 3 * 255 + 2;  // a run has at most 1 + 3·254 voxels
  std::vector<double> powers;  // τ^k per signature (row) and run length k (column); or empty
  // The table as the vectorised traversal reads it (one array per field; cls: 0 free,
  // 1 unknown, 5 unknown occplane, 2 occupied).
  std::vector<double> cls, entropy, invP, proximity;
  double buildSeconds = 0.0;
  const std::uint8_t* forwardOf(int octant) const {
    return forward.data() + static_cast<std::size_t>(octant) * static_cast<std::size_t>(voxels);
  }
};

namespace {

/// Which layout a metric reads (FastGainEngine's comment): 0 the full one, 1 (state, P),
/// 2 the state, 3 (occupied, proximity weight of the unknown voxels), 4 (state, occplane).
int layoutKind(GainMetric metric) {
  switch (metric) {
    case GainMetric::None:
      return 0;
    case GainMetric::RearSideVoxel:
      return 2;
    case GainMetric::ProximityCount:
      return 3;
    case GainMetric::VasquezGomez:
      return 4;
    default:
      return 1;  // OA, UV, RSE, AE, KR read the state and P
  }
}

double secondsSince(const std::chrono::steady_clock::time_point& t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Every metric of one view through the runs of `layout` (exact for the metrics the layout
/// was built for; see FastGainEngine); Id: the layout's signature id type.
template <typename Id>
GainValues traverse(const FastGainEngine::Layout& layout, const Id* ids,
                    const GridSnapshot& snapshot, const CameraIntrinsics& intrinsics,
                    const RenderOptions& options, const GainOptions& gain, const CameraPose& pose) {
  using Signature = FastGainEngine::Signature;
  constexpr std::size_t kMaxRun = FastGainEngine::Layout::kMaxRun;
  const Eigen::Vector3i n = snapshot.dims();
  const std::int64_t stride[3] = {std::int64_t(n.y()) * n.z(), n.z(), 1};
  const Signature* table = layout.table.data();
  const double* powers = layout.powers.empty() ? nullptr : layout.powers.data();
  Sums sum;
  forEachPixelRay(
      snapshot.origin(), snapshot.resolution(), n, intrinsics, options, pose,
      [&](const Eigen::Vector3d& eye, const Eigen::Vector3d& d, double tNear, double tFar) {
        RayWalk w;
        if (!startRay(eye, d, n, tNear, tFar, w)) {
          ++sum.vgUn;
          return;
        }
        double visibility = 1.0, rseRun = 0.0;
        bool prevUnknown = false, prevFree = true, registered = false;
        std::int64_t index = w.v.x() * stride[0] + w.v.y() * stride[1] + w.v.z();
        // The cube edges of the ray's direction octant.
        const std::uint8_t* forward = layout.forwardOf(
            (w.step[0] < 0 ? 4 : 0) | (w.step[1] < 0 ? 2 : 0) | (w.step[2] < 0 ? 1 : 0));
        // tn[a] = w.tAt(a, w.j[a]): the next crossing on each axis (the same expression,
        // kept instead of recomputed).
        double tn[3] = {w.tAt(0, 0), w.tAt(1, 0), w.tAt(2, 0)};
        // The crossing out of the box on each axis has a fixed index (j + the voxels left on
        // that side is invariant as the ray advances): the first of them, in the traversal's
        // order, is the box exit (the cube may reach beyond the box).
        long boxIndex[3] = {0, 0, 0};
        double tBox = kInf;
        int eBox = -1;
        for (int a = 0; a < 3; ++a) {
          if (w.step[a] == 0) continue;
          boxIndex[a] = w.step[a] > 0 ? n[a] - 1 - w.v[a] : w.v[a];
          const double tb = w.tAt(a, boxIndex[a]);
          if (tb < tBox) {
            tBox = tb;
            eBox = a;
          }
        }
        for (;;) {
          const std::size_t sigId = ids[index];
          const Signature& sig = table[sigId];
          if (sig.cls & 2) {  // occupied: one voxel, and the ray stops
            ++sum.visits;
            ++sum.runs;
            sum.kr += sig.entropy;
            sum.oa += visibility * sig.entropy;
            if (prevUnknown) {
              ++sum.rsv;
              sum.rse += rseRun;
            }
            if (!registered) {
              if (prevFree) ++sum.vgOcc;
              registered = true;
            }
            break;
          }
          // The run: this voxel and every voxel the ray crosses inside the homogeneous cube
          // of edge r + 1 with this voxel as its corner, along the ray's octant (all of this
          // voxel's signature): the ray leaves it at its (r + 1)-th crossing on some axis.
          long k = 1;
          bool ends = false;
          const int r = static_cast<int>(forward[index]) - 1;
          if (r > 0) {
            // Two events may end the run, whichever comes first in the traversal's order (time,
            // then axis): the crossing out of the cube, and the crossing out of the box.
            int e = -1;
            double tCube = kInf;
            for (int a = 0; a < 3; ++a) {
              if (w.step[a] == 0) continue;
              const double tc = w.tAt(a, w.j[a] + r);
              if (tc < tCube) {
                tCube = tc;
                e = a;
              }
            }
            const bool boxFirst = tBox < tCube || (tBox == tCube && eBox < e);
            const double tLimit = boxFirst ? tBox : tCube;
            const int eLimit = boxFirst ? eBox : e;
            const bool byRange = tLimit > w.t1;  // the ray's range ends first
            ends = byRange || boxFirst;
            for (int a = 0; a < 3; ++a) {
              if (w.step[a] == 0) continue;
              long cr;
              if (a == eLimit && !byRange) {
                // The axis whose crossing ends the run: every crossing before it is earlier.
                cr = boxFirst ? boxIndex[a] - w.j[a] : r;
              } else {
                // The crossings on axis a that happen before the run ends.
                auto before = [&](double t) {
                  return byRange ? t <= w.t1 : (t < tLimit || (t == tLimit && a < eLimit));
                };
                const double bound = byRange ? w.t1 : tLimit;
                // A first guess (the loops below make it exact): ⌈x⌉ without libm's call.
                const double x = (bound - w.tFirst[a]) * w.perUnit[a] - double(w.j[a]);
                cr = x > 0.0 ? (x < double(r) ? static_cast<long>(x) : long(r)) : 0L;
                if (cr < r && double(cr) < x) ++cr;
                while (cr > 0 && !before(w.tAt(a, w.j[a] + cr - 1))) --cr;
                while (cr < r && before(w.tAt(a, w.j[a] + cr))) ++cr;
              }
              if (cr == 0) continue;
              w.j[a] += cr;
              w.v[a] += w.step[a] * static_cast<int>(cr);
              index += w.step[a] * cr * stride[a];
              k += cr;
              tn[a] = w.tAt(a, w.j[a]);
            }
          }
          // Closed form of the run's k terms: Σ_{i<k} V τ^i = V (1 − τ^k) / (1 − τ).
          double weight, next;
          if (k == 1) {
            weight = visibility;
            next = visibility * sig.transmit;
          } else {
            const double tk = powers ? powers[sigId * kMaxRun + std::size_t(k)]
                                     : std::exp(static_cast<double>(k) * sig.logTransmit);
            weight = sig.p > 0.0 ? visibility * (1.0 - tk) * sig.invP : visibility * double(k);
            next = visibility * tk;
          }
          ++sum.runs;
          sum.visits += k;
          sum.kr += sig.entropy * double(k);
          sum.oa += weight * sig.entropy;
          if (sig.cls & 1) {
            sum.uv += weight;
            rseRun += weight * sig.entropy;
            sum.pc += sig.proximity * double(k);
            if (!registered && (sig.cls & 4)) {
              ++sum.vgOp;
              registered = true;
            }
            prevUnknown = true;
            prevFree = false;
          } else {
            rseRun = 0.0;
            prevUnknown = false;
            prevFree = true;
          }
          visibility = next;
          if (ends) break;
          // The next voxel (RayWalk::advance on the kept crossings; ties x, y, z).
          int a = 0;
          if (tn[1] < tn[a]) a = 1;
          if (tn[2] < tn[a]) a = 2;
          if (tn[a] > w.t1) break;
          w.v[a] += w.step[a];
          if (w.v[a] < 0 || w.v[a] >= n[a]) break;
          ++w.j[a];
          tn[a] = w.tAt(a, w.j[a]);
          index += w.step[a] * stride[a];
        }
        if (!registered) ++sum.vgUn;
      },
      [&] { ++sum.vgUn; });
  return sum.values(gain);
}

}  // namespace

FastGainEngine::FastGainEngine(const GridSnapshot& snapshot, const CameraIntrinsics& intrinsics,
                               const RenderOptions& options, const GainOptions& gain)
    : snapshot_(snapshot), options_(options), gain_(gain), vectorised_(vectorisedAvailable()) {
  options.validate();
  gain.validate();
  intrinsics_ = options.renderIntrinsics(intrinsics);
}

FastGainEngine::~FastGainEngine() = default;

void FastGainEngine::stampNeighbourhood() {
  if (!nearest2_.empty() || snapshot_.size() == 0) return;
  // Occplane flags and nearest-occupied squared distances, stamped from each occupied voxel.
  const GridSnapshot& s = snapshot_;
  const Eigen::Vector3i n = s.dims();
  const std::size_t count = static_cast<std::size_t>(s.size());
  const auto& states = s.states();
  const int reach = reachOf(gain_.proximityDistance, s.resolution());
  occplane_.assign(count, 0);
  nearest2_.assign(count, -1);
  for (int i = 0; i < n.x(); ++i)
    for (int j = 0; j < n.y(); ++j)
      for (int k = 0; k < n.z(); ++k) {
        if (states[s.index(i, j, k)] != VoxelState::Occupied) continue;
        for (int a = -reach; a <= reach; ++a)
          for (int b = -reach; b <= reach; ++b)
            for (int c = -reach; c <= reach; ++c) {
              const int x = i + a, y = j + b, z = k + c;
              if (!s.contains(x, y, z)) continue;
              const std::int64_t q = s.index(x, y, z);
              const long d2 = long(a) * a + long(b) * b + long(c) * c;
              if (nearest2_[q] < 0 || d2 < nearest2_[q]) nearest2_[q] = d2;
              if (std::abs(a) <= 1 && std::abs(b) <= 1 && std::abs(c) <= 1 && d2 > 0)
                occplane_[q] = 1;
            }
      }
}

const FastGainEngine::Layout& FastGainEngine::layout(int kind) {
  if (layouts_[kind]) return *layouts_[kind];
  const auto t0 = std::chrono::steady_clock::now();
  const GridSnapshot& s = snapshot_;
  const Eigen::Vector3i n = s.dims();
  const std::size_t count = static_cast<std::size_t>(s.size());
  const auto& states = s.states();
  const std::int64_t stride[3] = {std::int64_t(n.y()) * n.z(), n.z(), 1};
  const bool readsP = kind <= 1, readsProximity = kind == 0 || kind == 3,
             readsOccplane = kind == 0 || kind == 4;
  if (readsProximity || readsOccplane) stampNeighbourhood();
  const double dMax = gain_.proximityDistance;
  auto out = std::make_unique<Layout>();
  Layout& L = *out;

  // Signatures: voxels with equal (class, P, proximity weight) — as far as the layout reads
  // them — contribute equally.
  struct Key {
    std::uint8_t cls;
    float p;
    double w;
    bool operator==(const Key& o) const { return cls == o.cls && p == o.p && w == o.w; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      return std::hash<float>()(k.p) * 31 + std::hash<double>()(k.w) * 7 + k.cls;
    }
  };
  std::unordered_map<Key, std::uint32_t, KeyHash> ids;
  std::vector<std::uint32_t> signature(count);
  for (int i = 0; i < n.x(); ++i)
    for (int j = 0; j < n.y(); ++j)
      for (int k = 0; k < n.z(); ++k) {
        const std::int64_t q = s.index(i, j, k);
        Key key{0, readsP ? s.probability(i, j, k) : 0.0f, 0.0};
        if (states[q] == VoxelState::Unknown) {
          key.cls = 1 | (readsOccplane && occplane_[q] ? 4 : 0);
          if (readsProximity) key.w = proximityWeight(nearest2_[q], s.resolution(), dMax);
          // PC's own layout: an unknown voxel of weight 0 adds nothing and, like a free one,
          // does not stop the ray, so the two share a signature (longer runs).
          if (kind == 3 && key.w == 0.0) key.cls = 0;
        } else if (states[q] == VoxelState::Occupied) {
          key.cls = 2;
        }
        auto it = ids.find(key);
        if (it == ids.end()) {
          requireArg(L.table.size() < (1u << 24),
                     "FastGainEngine: more than 2^24 distinct voxel signatures");
          it = ids.emplace(key, static_cast<std::uint32_t>(L.table.size())).first;
          Signature sig;
          sig.cls = key.cls;
          sig.p = key.p;
          sig.entropy = binaryEntropy(sig.p);
          sig.transmit = 1.0 - sig.p;
          sig.logTransmit = sig.p < 1.0 ? std::log1p(-sig.p) : -kInf;
          sig.proximity = key.w;
          sig.invP = sig.p > 0.0 ? 1.0 / sig.p : 0.0;
          L.table.push_back(sig);
        }
        signature[q] = it->second;
      }

  // Forward cubes, per octant: the largest-square recurrence in 3-D, from the octant's far
  // corner back: s(v) = 1 + min over the 7 neighbours v + (a·sx, b·sy, c·sz), (a, b, c) ∈
  // {0, 1}³ \ 0, of s, when all of them have v's signature (a neighbour outside the box does not
  // limit it: the ray's range ends at the box exit), else 1; capped at 255. Exact: the cube of
  // edge m at v is v and the 7 neighbours' cubes of edge m − 1 (docs/information_gain.md).
  L.voxels = static_cast<std::int64_t>(count);
  L.forward.assign(8 * count + 4, 1);
  for (int o = 0; o < 8; ++o) {
    const int sx = (o & 4) ? -1 : 1, sy = (o & 2) ? -1 : 1, sz = (o & 1) ? -1 : 1;
    std::uint8_t* edge = L.forward.data() + static_cast<std::size_t>(o) * count;
    for (int ii = 0; ii < n.x(); ++ii) {
      const int i = sx > 0 ? n.x() - 1 - ii : ii;
      for (int jj = 0; jj < n.y(); ++jj) {
        const int j = sy > 0 ? n.y() - 1 - jj : jj;
        for (int kk = 0; kk < n.z(); ++kk) {
          const int k = sz > 0 ? n.z() - 1 - kk : kk;
          const std::int64_t q = i * stride[0] + j * stride[1] + k;
          int m = 254;
          bool same = true;
          for (int c = 1; c < 8 && same; ++c) {
            const int x = i + ((c & 4) ? sx : 0), y = j + ((c & 2) ? sy : 0),
                      z = k + ((c & 1) ? sz : 0);
            if (!s.contains(x, y, z)) continue;
            const std::int64_t u = x * stride[0] + y * stride[1] + z;
            if (signature[u] != signature[q])
              same = false;
            else
              m = std::min<int>(m, edge[u]);
          }
          edge[q] = static_cast<std::uint8_t>(same ? m + 1 : 1);
        }
      }
    }
  }
  if (L.table.size() <= 65536) {
    L.id16.assign(signature.begin(), signature.end());
    L.id16.resize(count + 2, 0);
  } else {
    L.id32 = std::move(signature);
  }
  if (L.table.size() <= 256) {
    L.packed.assign(8 * count + 2, 0);
    for (std::size_t o = 0; o < 8; ++o)
      for (std::size_t q = 0; q < count; ++q)
        L.packed[o * count + q] =
            static_cast<std::uint16_t>(L.forward[o * count + q] | (L.id16[q] << 8));
  }
  for (const Signature& sig : L.table) {
    L.cls.push_back((sig.cls & 2) ? 2.0 : (sig.cls & 1) ? ((sig.cls & 4) ? 5.0 : 1.0) : 0.0);
    L.entropy.push_back(sig.entropy);
    L.invP.push_back(sig.invP);
    L.proximity.push_back(sig.proximity);
  }

  // τ^k for every signature and run length k < kMaxRun, by repeated multiplication; skipped
  // (exp per run instead) for many signatures.
  if (L.table.size() <= 512) {
    L.powers.assign(L.table.size() * Layout::kMaxRun, 1.0);
    for (std::size_t g = 0; g < L.table.size(); ++g)
      for (std::size_t k = 1; k < Layout::kMaxRun; ++k)
        L.powers[g * Layout::kMaxRun + k] =
            L.powers[g * Layout::kMaxRun + k - 1] * L.table[g].transmit;
  }
  L.buildSeconds = secondsSince(t0);
  layouts_[kind] = std::move(out);
  return *layouts_[kind];
}

double FastGainEngine::prepare(GainMetric metric) {
  const int kind = layoutKind(metric);
  if (layouts_[kind]) return 0.0;
  return layout(kind).buildSeconds;
}

std::size_t FastGainEngine::signatureCount(GainMetric metric) {
  return layout(layoutKind(metric)).table.size();
}

double FastGainEngine::meanReach(GainMetric metric) {
  const Layout& L = layout(layoutKind(metric));
  double sum = 0.0;
  const std::size_t count = static_cast<std::size_t>(L.voxels);
  for (std::size_t q = 0; q < 8 * count; ++q) sum += L.forward[q] - 1;
  return count == 0 ? 0.0 : sum / (8.0 * static_cast<double>(count));
}

bool FastGainEngine::vectorisedAvailable() {
#if defined(HNBV_HAVE_AVX512_GAIN)
  static const bool available = detail::gainAvx512Available();
  return available;
#else
  return false;
#endif
}

void FastGainEngine::setVectorised(bool on) { vectorised_ = on && vectorisedAvailable(); }

bool FastGainEngine::vectorisedFor(GainMetric metric) {
  const Layout& L = layout(layoutKind(metric));
  return vectorised_ && !L.packed.empty() && !L.powers.empty();
}

namespace {

/// What the vectorised traversal computes for `metric` (None: all eight).
unsigned simdNeeds(GainMetric metric) {
  switch (metric) {
    case GainMetric::OcclusionAware:
      return detail::kGainNeedVisibility | detail::kGainNeedEntropy;
    case GainMetric::UnobservedVoxel:
      return detail::kGainNeedVisibility;
    case GainMetric::RearSideVoxel:
      return detail::kGainNeedRear;
    case GainMetric::RearSideEntropy:
      return detail::kGainNeedVisibility | detail::kGainNeedEntropy | detail::kGainNeedRear;
    case GainMetric::ProximityCount:
      return detail::kGainNeedProximity;
    case GainMetric::AverageEntropy:
    case GainMetric::Kriegel:
      return detail::kGainNeedEntropy;
    case GainMetric::VasquezGomez:
      return detail::kGainNeedClasses;
    default:
      return detail::kGainNeedAll;
  }
}

}  // namespace

GainValues FastGainEngine::run(int kind, const CameraPose& pose, GainMetric metric) {
  const Layout& L = layout(kind);
  if (vectorised_ && !L.packed.empty() && !L.powers.empty()) {
    // The vectorised traversal (information_gain_simd.h): the same rays, eight at a time.
    const GridSnapshot& s = snapshot_;
    const detail::ViewGeometry view =
        detail::makeViewGeometry(s.origin(), s.resolution(), s.dims(), pose, options_);
    Sums sum;
    const CameraIntrinsics& k = intrinsics_;
    if (view.empty) {
      sum.vgUn = std::int64_t(k.width) * k.height;
      return sum.values(gain_);
    }
    const std::size_t pixels = std::size_t(k.width) * std::size_t(k.height);
    if (pixelA_.size() != pixels) {
      // forEachPixelRay's pixel-centre coordinates, per pixel, once per intrinsics.
      pixelA_.resize(pixels);
      pixelB_.resize(pixels);
      for (int v = 0; v < k.height; ++v)
        for (int u = 0; u < k.width; ++u) {
          const std::size_t p = std::size_t(v) * std::size_t(k.width) + std::size_t(u);
          pixelA_[p] = -(u + 0.5 - k.cx) / k.fx;
          pixelB_[p] = -(v + 0.5 - k.cy) / k.fy;
        }
    }
    detail::GainSimdView w;
    for (int a = 0; a < 3; ++a) {
      w.eye[a] = view.eye[a];
      w.dims[a] = s.dims()[a];
      for (int b = 0; b < 3; ++b) w.rotation[3 * a + b] = view.rotation(a, b);
    }
    w.invResolution = 1.0 / s.resolution();
    w.nearPlane = view.nearPlane;
    w.farPlane = view.farPlane;
    w.width = k.width;
    w.height = k.height;
    w.pixelA = pixelA_.data();
    w.pixelB = pixelB_.data();
    detail::GainSimdLayout g;
    g.packed = L.packed.data();
    g.voxels = L.voxels;
    g.signatures = static_cast<int>(L.table.size());
    g.cls = L.cls.data();
    g.entropy = L.entropy.data();
    g.invP = L.invP.data();
    g.proximity = L.proximity.data();
    g.powers = L.powers.data();
    g.maxRun = static_cast<int>(Layout::kMaxRun);
    detail::GainSimdSums v{};
#if defined(HNBV_HAVE_AVX512_GAIN)
    detail::gainTraverseAvx512(w, g, simdNeeds(metric), v);
#endif
    sum.oa = v.oa;
    sum.uv = v.uv;
    sum.rse = v.rse;
    sum.pc = v.pc;
    sum.kr = v.kr;
    sum.rsv = std::llround(v.rsv);
    sum.visits = std::llround(v.visits);
    sum.vgOcc = std::llround(v.vgOcc);
    sum.vgOp = std::llround(v.vgOp);
    sum.vgUn = std::llround(v.vgUn);
    sum.runs = std::llround(v.runs);
    return sum.values(gain_);
  }
  return L.id16.empty() && !L.id32.empty()
             ? traverse(L, L.id32.data(), snapshot_, intrinsics_, options_, gain_, pose)
             : traverse(L, L.id16.data(), snapshot_, intrinsics_, options_, gain_, pose);
}

GainValues FastGainEngine::evaluate(const CameraPose& pose) { return run(0, pose); }

double FastGainEngine::value(const CameraPose& pose, GainMetric metric) {
  requireArg(metric != GainMetric::None, "FastGainEngine::value needs a metric, got none");
  return run(layoutKind(metric), pose, metric)[metric];
}

std::int64_t FastGainEngine::steps(const CameraPose& pose, GainMetric metric) {
  return run(layoutKind(metric), pose, metric).traversalSteps;
}

// --- counter ----------------------------------------------------------------------------------

const char* toString(GainImplementation implementation) {
  return implementation == GainImplementation::Reference ? "reference" : "fast";
}

GainImplementation gainImplementationFromString(const std::string& name) {
  const std::string n = lower(name);
  if (n == "reference") return GainImplementation::Reference;
  if (n == "fast") return GainImplementation::Fast;
  throw std::invalid_argument(
      concat("unknown gain implementation '", name, "': valid names are 'reference', 'fast'"));
}

InformationGainCounter::InformationGainCounter(std::unique_ptr<VisibilityCounter> inner,
                                               std::unique_ptr<GainEngine> engine,
                                               GainMetric metric)
    : inner_(std::move(inner)), engine_(std::move(engine)), metric_(metric) {
  requireArg(inner_ != nullptr && engine_ != nullptr,
             "InformationGainCounter needs a visibility counter and a gain engine");
  requireArg(metric != GainMetric::None,
             "InformationGainCounter needs a metric (GainMetric::None given)");
  name_ = concat(inner_->backendName(), "+", toString(metric), "/", engine_->implementationName());
}

VisibilityCounts InformationGainCounter::count(const CameraPose& pose) {
  VisibilityCounts c = inner_->count(pose);
  c.gainMetric = metric_;
  c.gain = engine_->value(pose, metric_);
  return c;
}

std::unique_ptr<InformationGainCounter> makeGainCounter(
    GainMetric metric, const std::string& backend, const GridSnapshot& snapshot,
    const std::vector<Landmark>& landmarks, const CameraIntrinsics& intrinsics,
    const RenderOptions& options, GainImplementation implementation, const GainOptions& gain) {
  requireArg(metric != GainMetric::None, "makeGainCounter needs a metric, got none");
  gain.validate();
  auto inner = makeVisibilityCounter(backend, snapshot, landmarks, intrinsics, options);
  std::unique_ptr<GainEngine> engine;
  if (implementation == GainImplementation::Reference)
    engine = std::make_unique<ReferenceGainEngine>(snapshot, intrinsics, options, gain);
  else
    engine = std::make_unique<FastGainEngine>(snapshot, intrinsics, options, gain);
  return std::make_unique<InformationGainCounter>(std::move(inner), std::move(engine), metric);
}

}  // namespace hnbv
