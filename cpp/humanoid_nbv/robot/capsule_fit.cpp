#include "humanoid_nbv/robot/capsule_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/pose.h"

namespace hnbv {

namespace {

struct Circle {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double r = 0.0;
  bool contains(const Eigen::Vector2d& p) const {
    return (p - c).norm() <= r + 1e-12 * std::max(1.0, r);
  }
};

Circle fromTwo(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return {0.5 * (a + b), 0.5 * (a - b).norm()};
}

Circle fromThree(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d ab = b - a, ac = c - a;
  const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  if (std::abs(d) < 1e-18) {  // collinear: the circle on the farthest pair
    Circle best = fromTwo(a, b);
    for (const Circle& k : {fromTwo(a, c), fromTwo(b, c)})
      if (k.r > best.r) best = k;
    return best;
  }
  const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
  const Eigen::Vector2d o(ac.y() * ab2 - ab.y() * ac2, ab.x() * ac2 - ac.x() * ab2);
  const Eigen::Vector2d centre = a + o / d;
  return {centre, std::max({(a - centre).norm(), (b - centre).norm(), (c - centre).norm()})};
}

/// Smallest enclosing circle (Welzl, iterative move-to-front form; expected linear time on
/// the shuffled points).
Circle enclosingCircle(std::vector<Eigen::Vector2d> pts) {
  std::mt19937 rng(12345);
  std::shuffle(pts.begin(), pts.end(), rng);
  Circle c{pts[0], 0.0};
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (c.contains(pts[i])) continue;
    c = {pts[i], 0.0};
    for (std::size_t j = 0; j < i; ++j) {
      if (c.contains(pts[j])) continue;
      c = fromTwo(pts[i], pts[j]);
      for (std::size_t k = 0; k < j; ++k)
        if (!c.contains(pts[k])) c = fromThree(pts[i], pts[j], pts[k]);
    }
  }
  return c;
}

void checkPoints(const std::vector<Eigen::Vector3d>& points) {
  requireArg(!points.empty(), "capsule fit: no point given");
  for (const Eigen::Vector3d& p : points)
    requireArg(p.allFinite(), "capsule fit: the points must be finite");
}

/// The tightest capsule along unit axis u (see fitCapsule).
Capsule alongAxis(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& u) {
  const Eigen::Vector3d v = u.unitOrthogonal(), w = u.cross(v);
  std::vector<Eigen::Vector2d> plane;
  plane.reserve(points.size());
  for (const Eigen::Vector3d& p : points) plane.emplace_back(p.dot(v), p.dot(w));
  const Circle circle = enclosingCircle(plane);
  const double r = circle.r + 1e-9;
  double lo = -std::numeric_limits<double>::infinity();  // segment end ≥ t_i − h_i for all i
  double hi = std::numeric_limits<double>::infinity();   // segment start ≤ t_i + h_i
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double t = points[i].dot(u);
    const double rho2 = (plane[i] - circle.c).squaredNorm();
    const double h = std::sqrt(std::max(0.0, r * r - rho2));
    lo = std::max(lo, t - h);
    hi = std::min(hi, t + h);
  }
  // Segment [t0, t1] = [hi, lo] when hi ≤ lo; otherwise one point in [lo, hi] suffices.
  double t0 = hi, t1 = lo;
  if (hi > lo) t0 = t1 = 0.5 * (lo + hi);
  const Eigen::Vector3d centre = circle.c.x() * v + circle.c.y() * w;
  Capsule c;
  c.a = centre + t0 * u;
  c.b = centre + t1 * u;
  c.radius = r;
  return c;
}

/// The three principal axes (covariance eigenvectors, largest first) of a point set.
std::vector<Eigen::Vector3d> principalAxes(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  std::vector<Eigen::Vector3d> axes;
  for (int k = 2; k >= 0; --k) axes.push_back(eig.eigenvectors().col(k).normalized());
  return axes;
}

/// The least-volume capsule among those along each axis (the first of equal volumes wins).
Capsule leastVolume(const std::vector<Eigen::Vector3d>& points,
                    const std::vector<Eigen::Vector3d>& axes) {
  Capsule best;
  double bestVolume = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& u : axes) {
    const Capsule c = alongAxis(points, u);
    const double v = capsuleVolume(c);
    if (v < bestVolume - 1e-15) bestVolume = v, best = c;
  }
  return best;
}

using Polygon = std::vector<Eigen::Vector3d>;

/// Part of a surface inside a convex cell: its faces clipped to the cell, and their capsule.
struct Piece {
  std::vector<Polygon> polygons;
  std::vector<Eigen::Vector3d> points;  // every polygon vertex
  Capsule capsule;
  double volume = 0.0;
  /// How far (m) the capsule reaches beyond the whole surface's extent (`all`'s), the worst of
  /// ± each axis used (reaching past a cut, into the rest of the mesh, does not count).
  double protrusion = 0.0;
  bool final = false;  // no cut lowers the protrusion
  void fit(const std::vector<Eigen::Vector3d>& all) {
    points.clear();
    for (const Polygon& poly : polygons) points.insert(points.end(), poly.begin(), poly.end());
    std::vector<Eigen::Vector3d> axes = principalAxes(points);
    for (int k = 0; k < 3; ++k) axes.push_back(Eigen::Vector3d::Unit(k));
    capsule = leastVolume(points, axes);
    volume = capsuleVolume(capsule);
    protrusion = 0.0;
    for (const Eigen::Vector3d& u : axes) {
      for (const Eigen::Vector3d d : {u, Eigen::Vector3d(-u)}) {
        double reach = -std::numeric_limits<double>::infinity();
        for (const Eigen::Vector3d& p : all) reach = std::max(reach, p.dot(d));
        const double capsuleReach = std::max(capsule.a.dot(d), capsule.b.dot(d)) + capsule.radius;
        protrusion = std::max(protrusion, capsuleReach - reach);
      }
    }
  }
};

struct Split {
  bool valid = false;
  double protrusion = 0.0;  // the worst child's, m
  double volume = 0.0;      // the children's, m³
  std::vector<Piece> children;
};

/// Sutherland–Hodgman against the plane n·x = t: the polygon's part with n·x ≤ t goes to
/// `below`, with n·x ≥ t to `above`; crossing points (and vertices on the plane) to both.
void clipPolygon(const Polygon& poly, const Eigen::Vector3d& n, double t, Polygon& below,
                 Polygon& above) {
  below.clear();
  above.clear();
  const std::size_t k = poly.size();
  for (std::size_t i = 0; i < k; ++i) {
    const Eigen::Vector3d& cur = poly[i];
    const Eigen::Vector3d& nxt = poly[(i + 1) % k];
    const double dc = n.dot(cur) - t, dn = n.dot(nxt) - t;
    if (dc <= 0) below.push_back(cur);
    if (dc >= 0) above.push_back(cur);
    if ((dc < 0 && dn > 0) || (dc > 0 && dn < 0)) {
      const Eigen::Vector3d x = cur + (nxt - cur) * (dc / (dc - dn));
      below.push_back(x);
      above.push_back(x);
    }
  }
}

/// Cuts every polygon of `pieces` by the plane n·x = t; pieces left empty are dropped.
std::vector<Piece> cutPieces(const std::vector<Piece>& pieces, const Eigen::Vector3d& n, double t) {
  std::vector<Piece> out;
  Polygon b, a;
  for (const Piece& piece : pieces) {
    Piece below, above;
    for (const Polygon& poly : piece.polygons) {
      clipPolygon(poly, n, t, b, a);
      if (!b.empty()) below.polygons.push_back(b);
      if (!a.empty()) above.polygons.push_back(a);
    }
    for (Piece* p : {&below, &above})
      if (!p->polygons.empty()) out.push_back(std::move(*p));
  }
  return out;
}

/// The piece's best cut, leaving at most `room` more pieces: one plane normal to one of its
/// principal axes at 1/6 … 5/6 of its extent, or two through its middle normal to two of
/// them (a square column needs both to fit tighter: either half alone protrudes more).
Split bestSplit(const Piece& piece, int room, const std::vector<Eigen::Vector3d>& all) {
  Split best;
  if (piece.points.size() < 4 || room < 1) return best;
  const std::vector<Eigen::Vector3d> axes = principalAxes(piece.points);
  double lo[3], hi[3];
  for (int k = 0; k < 3; ++k) {
    lo[k] = std::numeric_limits<double>::infinity(), hi[k] = -lo[k];
    for (const Eigen::Vector3d& p : piece.points) {
      lo[k] = std::min(lo[k], p.dot(axes[k]));
      hi[k] = std::max(hi[k], p.dot(axes[k]));
    }
  }
  auto consider = [&](std::vector<Piece> children) {
    if (children.size() < 2 || static_cast<int>(children.size()) - 1 > room) return;
    Split s;
    s.valid = true;
    for (Piece& c : children) {
      c.fit(all);
      s.protrusion = std::max(s.protrusion, c.protrusion);
      s.volume += c.volume;
    }
    s.children = std::move(children);
    if (!best.valid || s.protrusion < best.protrusion - 1e-12 ||
        (s.protrusion <= best.protrusion + 1e-12 && s.volume < best.volume))
      best = std::move(s);
  };
  for (int k = 0; k < 3; ++k) {
    if (!(hi[k] - lo[k] > 1e-9)) continue;
    for (int f = 1; f <= 5; ++f)
      consider(cutPieces({piece}, axes[k], lo[k] + (hi[k] - lo[k]) * f / 6.0));
    for (int j = k + 1; j < 3; ++j) {
      if (!(hi[j] - lo[j] > 1e-9)) continue;
      consider(cutPieces(cutPieces({piece}, axes[k], 0.5 * (lo[k] + hi[k])), axes[j],
                         0.5 * (lo[j] + hi[j])));
    }
  }
  return best;
}

}  // namespace

double capsuleVolume(const Capsule& c) {
  return kPi * c.radius * c.radius * ((c.b - c.a).norm() + 4.0 / 3.0 * c.radius);
}

double capsuleExcess(const Capsule& c, const std::vector<Eigen::Vector3d>& points) {
  const Eigen::Vector3d ab = c.b - c.a;
  const double len2 = ab.squaredNorm();
  double worst = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : points) {
    const double t = len2 > 0 ? std::clamp((p - c.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    worst = std::max(worst, (p - (c.a + t * ab)).norm() - c.radius);
  }
  return worst;
}

Capsule fitCapsule(const std::vector<Eigen::Vector3d>& points) {
  checkPoints(points);
  return leastVolume(points, principalAxes(points));
}

double capsuleSetExcess(const std::vector<Capsule>& capsules,
                        const std::vector<Eigen::Vector3d>& points) {
  requireArg(!capsules.empty(), "capsule set excess: no capsule given");
  double worst = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : points) {
    double best = std::numeric_limits<double>::infinity();
    for (const Capsule& c : capsules) best = std::min(best, capsuleExcess(c, {p}));
    worst = std::max(worst, best);
  }
  return worst;
}

std::vector<Capsule> fitCapsules(const std::vector<Eigen::Vector3d>& vertices,
                                 const std::vector<std::vector<int>>& faces, int maxPieces,
                                 double tolerance) {
  requireArg(maxPieces >= 1, "capsule split: maxPieces must be >= 1, got ", maxPieces);
  requireArg(tolerance > 0.0 && std::isfinite(tolerance),
             "capsule split: the tolerance must be > 0 m, got ", tolerance);
  Piece whole;
  std::vector<bool> used(vertices.size(), false);
  for (const std::vector<int>& face : faces) {
    Polygon poly;
    for (int i : face) {
      requireArg(i >= 0 && i < static_cast<int>(vertices.size()), "capsule split: face index ", i,
                 " out of range [0, ", vertices.size(), ")");
      if (!vertices[i].allFinite()) continue;
      used[i] = true;
      poly.push_back(vertices[i]);
    }
    if (!poly.empty()) whole.polygons.push_back(std::move(poly));
  }
  for (std::size_t i = 0; i < vertices.size(); ++i)
    if (!used[i] && vertices[i].allFinite()) whole.polygons.push_back({vertices[i]});
  requireArg(!whole.polygons.empty(), "capsule split: no finite vertex given");
  std::vector<Eigen::Vector3d> all;
  for (const Polygon& poly : whole.polygons) all.insert(all.end(), poly.begin(), poly.end());
  whole.fit(all);
  std::vector<Piece> pieces{std::move(whole)};
  while (static_cast<int>(pieces.size()) < maxPieces) {
    int k = -1;  // the piece that protrudes most
    for (int i = 0; i < static_cast<int>(pieces.size()); ++i)
      if (!pieces[i].final && (k < 0 || pieces[i].protrusion > pieces[k].protrusion)) k = i;
    if (k < 0 || pieces[k].protrusion <= tolerance) break;
    Split s = bestSplit(pieces[k], maxPieces - static_cast<int>(pieces.size()), all);
    if (!s.valid || s.protrusion >= pieces[k].protrusion - 1e-9) {
      pieces[k].final = true;
      continue;
    }
    pieces[k] = std::move(s.children[0]);
    for (std::size_t c = 1; c < s.children.size(); ++c) pieces.push_back(std::move(s.children[c]));
  }
  std::vector<Capsule> out;
  for (const Piece& p : pieces) out.push_back(p.capsule);
  return out;
}

Capsule boundingBoxCapsule(const std::vector<Eigen::Vector3d>& points) {
  checkPoints(points);
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : points) box.extend(p);
  const Eigen::Vector3d dims = box.sizes(), centre = box.center();
  int longest = 0;
  dims.maxCoeff(&longest);
  double sq = 0.0;
  for (int k = 0; k < 3; ++k)
    if (k != longest) sq += 0.25 * dims[k] * dims[k];
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  half[longest] = 0.5 * dims[longest];
  Capsule c;
  c.a = centre - half;
  c.b = centre + half;
  c.radius = std::sqrt(sq);
  return c;
}

}  // namespace hnbv
