// The fast gain engine's traversal, eight rays at a time (information_gain_simd.h). Built with
// -mavx512f -mavx512dq -mavx512vl -ffp-contract=off; includes no header with inline code but
// the intrinsics'.
//
// Each lane holds one ray; a lane whose ray ends takes the next ray of the view (expand-load
// from a chunk of set-up rays, themselves set up eight at a time and compress-stored), so the
// lanes stay busy until the last rays; two groups of eight lanes are stepped in turn. One
// iteration is one run per lane: the signature and forward cube of the lane's voxel (one
// gather), the run's crossings per axis (exact: see Stepper::step), its terms in closed form,
// and the crossing into the next voxel. Only the sums the asked metric reads are computed.
#include "humanoid_nbv/render/information_gain_simd.h"

#if defined(__AVX512F__) && defined(__AVX512DQ__) && defined(__AVX512VL__)
#include <immintrin.h>

namespace hnbv::detail {

namespace {

using V = __m512d;
using M = __mmask8;

inline V splat(double x) { return _mm512_set1_pd(x); }
/// m ? a : b, per lane.
inline V sel(M m, V a, V b) { return _mm512_mask_blend_pd(m, b, a); }
inline M lt(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
inline M le(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_LE_OQ); }
inline M eq(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_EQ_OQ); }
inline M neq(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_NEQ_UQ); }
inline V add(V a, V b) { return _mm512_add_pd(a, b); }
inline V sub(V a, V b) { return _mm512_sub_pd(a, b); }
inline V mul(V a, V b) { return _mm512_mul_pd(a, b); }
/// a + b where m, a elsewhere.
inline V addIf(M m, V a, V b) { return _mm512_mask_add_pd(a, m, a, b); }

constexpr double kInf = __builtin_inf();

/// Per-signature constants looked up by signature id: a permutation of one to four registers
/// for tables of ≤ 32 entries, a gather otherwise.
struct Lookup {
  int mode = 0;  // 0: ≤ 8 entries, 1: ≤ 16, 2: ≤ 32, 3: gather
  V t[4];
  const double* table = nullptr;
  void init(const double* values, int n) {
    table = values;
    mode = n <= 8 ? 0 : (n <= 16 ? 1 : (n <= 32 ? 2 : 3));
    double a[32];
    for (int i = 0; i < 32; ++i) a[i] = mode < 3 && i < n ? values[i] : 0.0;
    for (int i = 0; i < 4; ++i) t[i] = _mm512_loadu_pd(a + 8 * i);
  }
  V get(M active, __m512i id64, __m256i id32) const {
    if (mode == 0) return _mm512_permutexvar_pd(id64, t[0]);
    if (mode == 1) return _mm512_permutex2var_pd(t[0], id64, t[1]);
    if (mode == 2)
      return _mm512_mask_blend_pd(_mm512_test_epi64_mask(id64, _mm512_set1_epi64(16)),
                                  _mm512_permutex2var_pd(t[0], id64, t[1]),
                                  _mm512_permutex2var_pd(t[2], id64, t[3]));
    return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), active, id32, table, 8);
  }
};

// The set-up rays of a chunk, one array per field (structure of arrays): per axis a,
// t_a(0) (+∞ on an axis the ray does not move on), Δt_a (0 there), 1 / Δt_a (0 there) and the
// index of the crossing out of the box; the end of the ray's range; the box exit's crossing
// parameter and axis; the voxel index (C order); the octant × voxels (the packed table's
// offset); per axis the index change of one step.
// clang-format off
enum Field {
  kTF0, kTF1, kTF2, kTD0, kTD1, kTD2, kPU0, kPU1, kPU2, kBX0, kBX1, kBX2,
  kT1, kTBox, kEBox, kIdx, kOct, kDI0, kDI1, kDI2, kFields
};
// clang-format on
constexpr int kChunk = 256;
constexpr int kRefillAt = 2;  // free lanes that make a group take new rays

struct Chunk {
  alignas(64) double f[kFields][kChunk + 8];
  int count = 0, pos = 0;
};

/// Sets up the rays of pixels [p0, p1) as startRay does (information_gain.cpp), term by term;
/// keeps those that reach the box (count), counts the others in vgUn.
void setUp(const GainSimdView& w, const GainSimdLayout& L, long p0, long p1, Chunk& c, V& vgUn) {
  c.count = 0;
  c.pos = 0;
  const double n[3] = {double(w.dims[0]), double(w.dims[1]), double(w.dims[2])};
  const double stride[3] = {double(w.dims[1]) * w.dims[2], double(w.dims[2]), 1.0};
  const V inv = splat(w.invResolution), tNear = splat(w.nearPlane), tFar = splat(w.farPlane);
  const V one = splat(1.0), zero = _mm512_setzero_pd(), inf = splat(kInf);
  for (long p = p0; p < p1; p += 8) {
    const int lanes = p1 - p < 8 ? int(p1 - p) : 8;
    const M valid = M((1u << lanes) - 1u);
    const V a = _mm512_maskz_loadu_pd(valid, w.pixelA + p),
            b = _mm512_maskz_loadu_pd(valid, w.pixelB + p);
    // ViewGeometry::direction: (R(i,0) + R(i,1)·a + R(i,2)·b) / r.
    V d[3];
    for (int i = 0; i < 3; ++i)
      d[i] = mul(add(add(splat(w.rotation[3 * i]), mul(splat(w.rotation[3 * i + 1]), a)),
                     mul(splat(w.rotation[3 * i + 2]), b)),
                 inv);
    // startRay's clipping: one division per axis, products with the reciprocal.
    V tEnter = splat(-kInf), tExit = inf, enterAxis = splat(-1.0), invD[3];
    M ok = valid;
    for (int ax = 0; ax < 3; ++ax) {
      const V e = splat(w.eye[ax]);
      const M z = eq(d[ax], zero);
      if (w.eye[ax] < 0.0 || w.eye[ax] > n[ax]) ok &= M(~z);
      invD[ax] = _mm512_div_pd(one, d[ax]);
      const V t1 = mul(sub(zero, e), invD[ax]);
      const V t2 = mul(sub(splat(n[ax]), e), invD[ax]);
      const M sw = _mm512_cmp_pd_mask(t1, t2, _CMP_GT_OQ);
      const V lo = sel(sw, t2, t1), hi = sel(sw, t1, t2);
      const M nz = M(~z);
      const M up = nz & _mm512_cmp_pd_mask(lo, tEnter, _CMP_GT_OQ);
      tEnter = sel(up, lo, tEnter);
      enterAxis = sel(up, splat(double(ax)), enterAxis);
      tExit = sel(nz & lt(hi, tExit), hi, tExit);
    }
    ok &= le(tEnter, tExit);
    // startRay.
    const V t0 = sel(lt(tNear, tEnter), tEnter, tNear);  // std::max(tNear, tEnter)
    const V tEnd = sel(lt(tExit, tFar), tExit, tFar);    // std::min(tFar, tExit)
    ok &= lt(t0, tEnd);
    const M enter = _mm512_cmp_pd_mask(tEnter, tNear, _CMP_GT_OQ);
    V v[3], tF[3], tD[3], pu[3], bx[3], di[3];
    M pos[3], neg[3];
    for (int ax = 0; ax < 3; ++ax) {
      const V p = add(splat(w.eye[ax]), mul(t0, d[ax]));
      const V f = _mm512_roundscale_pd(p, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
      v[ax] = _mm512_min_pd(_mm512_max_pd(f, zero), splat(n[ax] - 1.0));
      pos[ax] = _mm512_cmp_pd_mask(d[ax], zero, _CMP_GT_OQ);
      neg[ax] = lt(d[ax], zero);
    }
    for (int ax = 0; ax < 3; ++ax) {
      const M ea = enter & eq(enterAxis, splat(double(ax)));
      v[ax] = sel(ea, sel(pos[ax], zero, splat(n[ax] - 1.0)), v[ax]);
    }
    V tBox = inf, eBox = splat(-1.0);
    for (int ax = 0; ax < 3; ++ax) {
      const M mv = pos[ax] | neg[ax];
      tD[ax] = sel(mv, _mm512_abs_pd(invD[ax]), zero);
      pu[ax] = sel(mv, _mm512_abs_pd(d[ax]), zero);
      const V boundary = sel(pos[ax], add(v[ax], one), v[ax]);
      tF[ax] = sel(mv, mul(sub(boundary, splat(w.eye[ax])), invD[ax]), inf);
      bx[ax] = sel(pos[ax], sub(splat(n[ax] - 1.0), v[ax]), sel(neg[ax], v[ax], zero));
      const V tb = add(tF[ax], mul(bx[ax], tD[ax]));
      const M m = mv & lt(tb, tBox);
      tBox = sel(m, tb, tBox);
      eBox = sel(m, splat(double(ax)), eBox);
      di[ax] = sel(pos[ax], splat(stride[ax]), sel(neg[ax], splat(-stride[ax]), zero));
    }
    const V idx = add(add(mul(v[0], splat(stride[0])), mul(v[1], splat(stride[1]))), v[2]);
    V oct = zero;
    oct = addIf(neg[0], oct, splat(4.0));
    oct = addIf(neg[1], oct, splat(2.0));
    oct = addIf(neg[2], oct, one);
    oct = mul(oct, splat(double(L.voxels)));
    vgUn = addIf(M(valid & ~ok), vgUn, one);
    const V fields[kFields] = {tF[0], tF[1], tF[2], tD[0], tD[1], tD[2], pu[0],
                               pu[1], pu[2], bx[0], bx[1], bx[2], tEnd,  tBox,
                               eBox,  idx,   oct,   di[0], di[1], di[2]};
    for (int k = 0; k < kFields; ++k)
      _mm512_mask_compressstoreu_pd(&c.f[k][c.count], ok, fields[k]);
    c.count += __builtin_popcount(unsigned(ok));
  }
}

/// One group of eight lanes: each lane's ray, its crossings so far j_a, P_v, RSE's open run
/// and its flags.
struct Lanes {
  V f[kFields];
  V j[3], vis, rseRun;
  M active = 0, prevUnknown = 0, prevFree = 0, registered = 0;
  Lanes() {
    for (V& x : f) x = _mm512_setzero_pd();
    for (int a = 0; a < 3; ++a) j[a] = _mm512_setzero_pd();
    vis = splat(1.0);
    rseRun = _mm512_setzero_pd();
  }
};

/// The view's sums, per lane.
struct Accumulators {
  V oa, uv, rse, pc, kr, rsv, visits, vgOcc, vgOp, vgUn, runs;
  Accumulators() {
    oa = uv = rse = pc = kr = rsv = visits = vgOcc = vgOp = vgUn = runs = _mm512_setzero_pd();
  }
};

/// The rays of the view, set up a chunk at a time.
struct RaySource {
  const GainSimdView& w;
  const GainSimdLayout& L;
  Chunk chunk;
  long nextPixel = 0, total = 0;
  RaySource(const GainSimdView& view, const GainSimdLayout& layout)
      : w(view), L(layout), total(long(view.width) * view.height) {}

  /// Gives the free lanes of `s` the next rays (as many as are left).
  void refill(Lanes& s, V& vgUn) {
    const V zero = _mm512_setzero_pd(), one = splat(1.0);
    M freeLanes = M(~s.active);
    while (freeLanes) {
      if (chunk.pos == chunk.count) {
        if (nextPixel >= total) return;
        const long p1 = nextPixel + kChunk < total ? nextPixel + kChunk : total;
        setUp(w, L, nextPixel, p1, chunk, vgUn);
        nextPixel = p1;
        continue;
      }
      M take = freeLanes;
      const int avail = chunk.count - chunk.pos;
      while (__builtin_popcount(unsigned(take)) > avail)
        take = M(take & ~(1u << (31 - __builtin_clz(unsigned(take)))));
      for (int k = 0; k < kFields; ++k)
        s.f[k] = _mm512_mask_expandloadu_pd(s.f[k], take, &chunk.f[k][chunk.pos]);
      for (int ax = 0; ax < 3; ++ax) s.j[ax] = sel(take, zero, s.j[ax]);
      s.vis = sel(take, one, s.vis);
      s.rseRun = sel(take, zero, s.rseRun);
      s.prevUnknown &= M(~take);
      s.prevFree |= take;
      s.registered &= M(~take);
      chunk.pos += __builtin_popcount(unsigned(take));
      s.active |= take;
      freeLanes &= M(~take);
    }
  }
};

/// One run per active lane of `s` (see the file comment), computing only the sums the metrics
/// of `Needs` (kGainNeed* bits) read.
template <unsigned Needs>
struct Stepper {
  static constexpr bool kVis = Needs & kGainNeedVisibility, kH = Needs & kGainNeedEntropy,
                        kRear = Needs & kGainNeedRear, kProx = Needs & kGainNeedProximity,
                        kVG = Needs & kGainNeedClasses;
  const GainSimdLayout& L;
  Lookup cls, entropy, invP, proximity;
  explicit Stepper(const GainSimdLayout& layout) : L(layout) {
    cls.init(L.cls, L.signatures);
    entropy.init(L.entropy, L.signatures);
    invP.init(L.invP, L.signatures);
    proximity.init(L.proximity, L.signatures);
  }

  __attribute__((always_inline)) inline void step(Lanes& s, Accumulators& acc) const {
    const V one = splat(1.0), zero = _mm512_setzero_pd(), inf = splat(kInf);
    const V maxRun = splat(double(L.maxRun));
    const __m256i mask16 = _mm256_set1_epi32(0xFFFF), mask8 = _mm256_set1_epi32(0xFF);
    V* f = s.f;
    V* j = s.j;
    const M active = s.active;
    V& vis = s.vis;
    V& rseRun = s.rseRun;

    // The lane's voxel: signature and forward-cube edge.
    const V idx = f[kIdx];
    const __m256i vf = _mm512_cvttpd_epi32(add(f[kOct], idx));
    const __m256i both = _mm256_and_si256(
        _mm256_mmask_i32gather_epi32(_mm256_setzero_si256(), active, vf, L.packed, 2), mask16);
    const __m256i sig32 = _mm256_srli_epi32(both, 8);
    const __m256i edge32 = _mm256_and_si256(both, mask8);
    const __m512i sig64 = _mm512_cvtepu32_epi64(sig32);
    const V c = cls.get(active, sig64, sig32);
    const V h = kH ? entropy.get(active, sig64, sig32) : zero;
    const M occplane = _mm512_cmp_pd_mask(c, splat(4.0), _CMP_GE_OQ);
    const M occ = active & eq(c, splat(2.0));
    const M unknown = active & (eq(c, one) | occplane);

    // Occupied: one voxel, and the ray stops.
    acc.visits = addIf(occ, acc.visits, one);
    acc.runs = addIf(occ, acc.runs, one);
    if constexpr (kH) acc.kr = addIf(occ, acc.kr, h);
    if constexpr (kVis && kH) acc.oa = addIf(occ, acc.oa, mul(vis, h));
    if constexpr (kRear) {
      const M rear = occ & s.prevUnknown;
      acc.rsv = addIf(rear, acc.rsv, one);
      if constexpr (kVis && kH) acc.rse = addIf(rear, acc.rse, rseRun);
    }
    if constexpr (kVG) {
      acc.vgOcc = addIf(M(occ & ~s.registered & s.prevFree), acc.vgOcc, one);
      s.registered |= occ;
    }
    M done = occ;
    const M live = M(active & ~occ);

    // The run: this voxel and the ones the ray crosses inside its forward cube (edge r + 1,
    // r ≥ 0), and the crossing out of it. As the scalar traversal's run followed by its step
    // into the next voxel, in one: the run ends at the first, in the traversal's order, of the
    // crossing out of the cube (t_e(j_e + r)), out of the box (the box's crossing ends it when
    // it is the cube's too: same voxels, the ray leaves), or the end of the range; unless it
    // ends the ray, the cube's crossing is taken (the next voxel: for r = 0 the scalar step).
    const V r = sub(_mm512_cvtepi32_pd(edge32), one);
    V tCube = inf, e = splat(-1.0);
    for (int ax = 0; ax < 3; ++ax) {
      const V tc = add(f[kTF0 + ax], mul(add(j[ax], r), f[kTD0 + ax]));
      const M m = lt(tc, tCube);
      tCube = sel(m, tc, tCube);
      e = sel(m, splat(double(ax)), e);
    }
    const V tBox = f[kTBox], eBox = f[kEBox], t1 = f[kT1];
    const M boxFirst = lt(tBox, tCube) | (eq(tBox, tCube) & le(eBox, e));
    const V tLimit = sel(boxFirst, tBox, tCube), eLimit = sel(boxFirst, eBox, e);
    const M byRange = _mm512_cmp_pd_mask(tLimit, t1, _CMP_GT_OQ);
    const M ends = live & (byRange | boxFirst);
    const V bound = sel(byRange, t1, tLimit);
    V k = one;
    for (int ax = 0; ax < 3; ++ax) {
      const V tF = f[kTF0 + ax], tD = f[kTD0 + ax], pu = f[kPU0 + ax];
      const M mv = live & neq(pu, zero);
      if (!mv) continue;
      const V axis = splat(double(ax));
      const M special = mv & eq(eLimit, axis) & M(~byRange);
      const M general = mv & M(~special);
      // The crossings on this axis before the run ends: ⌈x⌉, clamped to [0, r], for the
      // crossing position x = (bound − t_a(0))·|d_a| − j_a. Each of x and the computed crossing
      // parameters t_a(j) is within ~1e-12 crossings of its exact value (a few roundings of
      // numbers ≤ 10^3), so when x is ≥ 1e-6 from every integer, t_a(j_a + ⌈x⌉ − 1) < bound
      // < t_a(j_a + ⌈x⌉) strictly and the count is the scalar traversal's. Otherwise (ties at
      // edges and corners, rays through lattice points) the crossings on both sides of the
      // guess are compared exactly as the scalar traversal compares them, until it is exact.
      const V x = sub(mul(sub(bound, tF), pu), j[ax]);
      V cr = _mm512_roundscale_pd(x, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC);
      cr = _mm512_min_pd(_mm512_max_pd(cr, zero), r);
      const V near = _mm512_roundscale_pd(x, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
      const M uncertain = general & lt(_mm512_abs_pd(sub(x, near)), splat(1e-6));
      if (uncertain) {
        // before(t): the crossing at t happens before the run ends — t ≤ t1 when the range
        // ends it, else t < tLimit, or t = tLimit on an axis before eLimit (the tie order).
        const M tieBefore = byRange | lt(axis, eLimit);
        auto before = [&](V t) {
          return M(_mm512_mask_cmp_pd_mask(tieBefore, t, bound, _CMP_LE_OQ) |
                   _mm512_mask_cmp_pd_mask(M(~tieBefore), t, bound, _CMP_LT_OQ));
        };
        V jc = add(j[ax], cr);
        M down = uncertain & _mm512_cmp_pd_mask(cr, zero, _CMP_GT_OQ) &
                 M(~before(add(tF, mul(sub(jc, one), tD))));
        M up = uncertain & lt(cr, r) & before(add(tF, mul(jc, tD)));
        while (down) {
          cr = _mm512_mask_sub_pd(cr, down, cr, one);
          jc = add(j[ax], cr);
          down &=
              _mm512_cmp_pd_mask(cr, zero, _CMP_GT_OQ) & M(~before(add(tF, mul(sub(jc, one), tD))));
        }
        while (up) {
          cr = _mm512_mask_add_pd(cr, up, cr, one);
          jc = add(j[ax], cr);
          up &= lt(cr, r) & before(add(tF, mul(jc, tD)));
        }
      }
      cr = sel(special, sel(boxFirst, sub(f[kBX0 + ax], j[ax]), r), cr);
      cr = sel(mv, cr, zero);
      k = add(k, cr);
      // The cube's crossing, into the next voxel (exact integers: fused multiply-adds).
      const V moves = _mm512_mask_add_pd(cr, M(special & ~boxFirst), cr, one);
      j[ax] = add(j[ax], moves);
      f[kIdx] = _mm512_fmadd_pd(f[kDI0 + ax], moves, f[kIdx]);
    }

    // The run's terms in closed form: Σ_{i<k} V τ^i = V (1 − τ^k) / (1 − τ).
    const M liveUnknown = live & unknown;
    const M liveFree = M(live & ~unknown);
    acc.runs = addIf(live, acc.runs, one);
    acc.visits = addIf(live, acc.visits, k);
    if constexpr (kH) acc.kr = addIf(live, acc.kr, mul(h, k));
    if constexpr (kVis) {
      const V sigD = _mm512_cvtepi32_pd(sig32);
      const __m256i powIdx = _mm512_cvttpd_epi32(add(mul(sigD, maxRun), k));
      const V tk = _mm512_mask_i32gather_pd(one, live, powIdx, L.powers, 8);
      const V ip = invP.get(live, sig64, sig32);
      const V general = sel(_mm512_cmp_pd_mask(ip, zero, _CMP_GT_OQ),
                            mul(mul(vis, sub(one, tk)), ip), mul(vis, k));
      const V weight = sel(eq(k, one), vis, general);
      acc.uv = addIf(liveUnknown, acc.uv, weight);
      if constexpr (kH) {
        acc.oa = addIf(live, acc.oa, mul(weight, h));
        if constexpr (kRear) {
          rseRun = addIf(liveUnknown, rseRun, mul(weight, h));
          rseRun = sel(liveFree, zero, rseRun);
        }
      }
      vis = sel(live, mul(vis, tk), vis);
    }
    if constexpr (kProx) {
      const V prox = proximity.get(liveUnknown, sig64, sig32);
      acc.pc = addIf(liveUnknown, acc.pc, mul(prox, k));
    }
    if constexpr (kVG) {
      const M op = liveUnknown & M(~s.registered) & occplane;
      acc.vgOp = addIf(op, acc.vgOp, one);
      s.registered |= op;
      s.prevFree = M((s.prevFree & ~live) | liveFree);
    }
    if constexpr (kRear) s.prevUnknown = M((s.prevUnknown & ~live) | liveUnknown);
    done |= ends;

    if constexpr (kVG) acc.vgUn = addIf(M(done & ~s.registered), acc.vgUn, one);
    s.active &= M(~done);
  }
};

}  // namespace

bool gainAvx512Available() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
         __builtin_cpu_supports("avx512vl");
}

namespace {

template <unsigned Needs>
void traverse(const GainSimdView& w, const GainSimdLayout& L, GainSimdSums& out) {
  // Two groups of eight lanes stepped in turn: their gathers and dependency chains are
  // independent, so the core overlaps one group's memory latency with the other's arithmetic.
  RaySource source(w, L);
  const Stepper<Needs> stepper(L);
  Accumulators acc;
  Lanes a, b;
  for (;;) {
    // A group is refilled once kRefillAt of its lanes are free (expand-loads cost the same for
    // one lane as for eight), or when it has none left.
    if (__builtin_popcount(unsigned(M(~a.active))) >= kRefillAt || !a.active)
      source.refill(a, acc.vgUn);
    if (__builtin_popcount(unsigned(M(~b.active))) >= kRefillAt || !b.active)
      source.refill(b, acc.vgUn);
    if (!a.active && !b.active) break;
    if (a.active) stepper.step(a, acc);
    if (b.active) stepper.step(b, acc);
  }
  const Accumulators& s = acc;
  out.oa += _mm512_reduce_add_pd(s.oa);
  out.uv += _mm512_reduce_add_pd(s.uv);
  out.rse += _mm512_reduce_add_pd(s.rse);
  out.pc += _mm512_reduce_add_pd(s.pc);
  out.kr += _mm512_reduce_add_pd(s.kr);
  out.rsv += _mm512_reduce_add_pd(s.rsv);
  out.visits += _mm512_reduce_add_pd(s.visits);
  out.vgOcc += _mm512_reduce_add_pd(s.vgOcc);
  out.vgOp += _mm512_reduce_add_pd(s.vgOp);
  out.vgUn += _mm512_reduce_add_pd(s.vgUn);
  out.runs += _mm512_reduce_add_pd(s.runs);
}

}  // namespace

void gainTraverseAvx512(const GainSimdView& w, const GainSimdLayout& L, unsigned needs,
                        GainSimdSums& out) {
  switch (needs) {
    case kGainNeedVisibility | kGainNeedEntropy:  // OA
      return traverse<kGainNeedVisibility | kGainNeedEntropy>(w, L, out);
    case kGainNeedVisibility:  // UV
      return traverse<kGainNeedVisibility>(w, L, out);
    case kGainNeedVisibility | kGainNeedEntropy | kGainNeedRear:  // RSE
      return traverse<kGainNeedVisibility | kGainNeedEntropy | kGainNeedRear>(w, L, out);
    case kGainNeedRear:  // RSV
      return traverse<kGainNeedRear>(w, L, out);
    case kGainNeedProximity:  // PC
      return traverse<kGainNeedProximity>(w, L, out);
    case kGainNeedEntropy:  // AE, KR
      return traverse<kGainNeedEntropy>(w, L, out);
    case kGainNeedClasses:  // VG
      return traverse<kGainNeedClasses>(w, L, out);
    default:  // every metric
      return traverse<kGainNeedAll>(w, L, out);
  }
}

}  // namespace hnbv::detail

#else  // built without the AVX-512 flags: never called (gainAvx512Available() is false)

namespace hnbv::detail {
bool gainAvx512Available() { return false; }
void gainTraverseAvx512(const GainSimdView&, const GainSimdLayout&, unsigned, GainSimdSums&) {}
}  // namespace hnbv::detail

#endif
