// humanoid_nbv._core.grid: occupancy grid, planning snapshot, distance field.
#include <octomap/OcTree.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "humanoid_nbv/grid/distance_field.h"
#include "humanoid_nbv/grid/ground_truth.h"
#include "humanoid_nbv/grid/landmark_picking.h"
#include "humanoid_nbv/grid/observable_surface.h"
#include "humanoid_nbv/grid/occupancy_grid.h"
#include "humanoid_nbv/grid/snapshot.h"
#include "numpy_convert.h"
#include "options_binding.h"

namespace hnbv::python {

namespace {

/// states (nx, ny, nz) uint8 read-only array viewing the snapshot's memory (zero-copy, kept
/// alive by `owner`). Read-only: a write through it could store a value that is no state (9),
/// which every consumer would misread (issue 18 W8); build a new GridSnapshot from an edited
/// copy instead.
py::array statesView(GridSnapshot& s, py::handle owner) {
  const Eigen::Vector3i n = s.dims();
  const auto item = static_cast<py::ssize_t>(sizeof(VoxelState));
  py::array view(py::dtype::of<std::uint8_t>(), {n.x(), n.y(), n.z()},
                 {item * n.y() * n.z(), item * n.z(), item},
                 reinterpret_cast<const std::uint8_t*>(s.states().data()), owner);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return view;
}

GridSnapshot snapshotFromArray(const ArrayLike& origin, double resolution,
                               const py::handle& states) {
  // Integer (or bool) arrays only, values checked before any narrowing: a float 1.9 or an
  // int −254 cast to uint8 would silently become 1 (unknown) or 2 (occupied) (issue 18 W8).
  const py::array raw = py::array::ensure(py::reinterpret_borrow<py::object>(states));
  requireArg(static_cast<bool>(raw), "states must be an integer array of shape (nx, ny, nz)");
  const char kind = raw.dtype().kind();
  requireArg(kind == 'i' || kind == 'u' || kind == 'b',
             "states must be an integer array (0 free, 1 unknown, 2 occupied), got dtype ",
             std::string(py::str(raw.dtype())));
  auto array = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(raw);
  requireArg(static_cast<bool>(array), "states must be an integer array of shape (nx, ny, nz)");
  requireArg(array.ndim() == 3, "states must have shape (nx, ny, nz), got ", shapeString(array));
  std::vector<VoxelState> values(static_cast<std::size_t>(array.size()));
  const std::int64_t* data = array.data();
  for (std::size_t i = 0; i < values.size(); ++i) {
    requireArg(data[i] >= 0 && data[i] <= 2,
               "states must hold 0 (free), 1 (unknown) or 2 (occupied), got ", data[i]);
    values[i] = static_cast<VoxelState>(data[i]);
  }
  return {toFixed<3, 1>(origin, "origin"), resolution,
          Eigen::Vector3i(int(array.shape(0)), int(array.shape(1)), int(array.shape(2))),
          std::move(values)};
}

/// Probabilities (nx, ny, nz) float32 (a copy; the states' defaults when none were set).
py::array_t<float> probabilitiesArray(const GridSnapshot& s) {
  const Eigen::Vector3i n = s.dims();
  py::array_t<float> out({n.x(), n.y(), n.z()});
  const std::vector<float> p = s.probabilities();
  std::copy(p.begin(), p.end(), out.mutable_data());
  return out;
}

/// Sets (or, with None, clears) a snapshot's probabilities from an (nx, ny, nz) array.
void setProbabilitiesFrom(GridSnapshot& s, const py::object& values) {
  if (values.is_none()) {
    s.setProbabilities({});
    return;
  }
  auto array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(values);
  requireArg(static_cast<bool>(array), "probabilities must be a float array of shape (nx, ny, nz)");
  const Eigen::Vector3i n = s.dims();
  requireArg(array.ndim() == 3 && array.shape(0) == n.x() && array.shape(1) == n.y() &&
                 array.shape(2) == n.z(),
             "probabilities must have the snapshot's shape (", n.x(), ", ", n.y(), ", ", n.z(),
             "), got ", shapeString(array));
  s.setProbabilities(std::vector<float>(array.data(), array.data() + array.size()));
}

py::tuple boxTuple(const Eigen::AlignedBox3d& b) {
  return py::make_tuple(Eigen::Vector3d(b.min()), Eigen::Vector3d(b.max()));
}

Eigen::AlignedBox3d boxFrom(const ArrayLike& lo, const ArrayLike& hi) {
  return Eigen::AlignedBox3d(toFixed<3, 1>(lo, "roi_min"), toFixed<3, 1>(hi, "roi_max"));
}

py::dict statsDict(const CarveStats& c) {
  py::dict d;
  d["newly_free"] = c.newlyFree;
  d["newly_occupied"] = c.newlyOccupied;
  d["revealed"] = c.revealed;
  d["free_updates"] = c.freeUpdates;
  d["occupied_updates"] = c.occupiedUpdates;
  d["rays"] = c.rays;
  d["shadowed"] = c.shadowed;
  d["partly_seen"] = c.partlySeen;
  return d;
}

py::dict countsDict(const std::array<std::int64_t, 3>& c) {
  py::dict d;
  d["free"] = c[0];
  d["unknown"] = c[1];
  d["occupied"] = c[2];
  return d;
}

}  // namespace

void bind_grid(py::module_ m) {
  m.doc() = "Occupancy grid over the region of interest, planning snapshots, distance field.";

  py::enum_<VoxelState>(m, "VoxelState", "Voxel state (uint8 values in snapshot arrays).")
      .value("FREE", VoxelState::Free)
      .value("UNKNOWN", VoxelState::Unknown)
      .value("OCCUPIED", VoxelState::Occupied);

  py::class_<GridSnapshot>(m, "GridSnapshot", R"doc(
Dense copy of the grid's states over the region of interest, for one planning step.

Voxel (i, j, k) spans [origin + r·(i, j, k), origin + r·(i+1, j+1, k+1)) in the world frame
(m). Outside the box the environment is known: below z = 0 is the ground (occupied), every
other voxel is free.
)doc")
      .def(py::init([](const ArrayLike& origin, double resolution, const py::handle& states,
                       const py::object& probabilities) {
             GridSnapshot s = snapshotFromArray(origin, resolution, states);
             setProbabilitiesFrom(s, probabilities);
             return s;
           }),
           py::arg("origin"), py::arg("resolution"), py::arg("states"),
           py::arg("probabilities") = py::none(),
           "origin (3,) m, resolution r (m), states (nx, ny, nz) of 0 free / 1 unknown / 2 "
           "occupied (copied); probabilities: optional (nx, ny, nz) occupancy probabilities in "
           "[0, 1] (copied; None: each state's default, see `probabilities`).")
      .def_property_readonly("origin", &GridSnapshot::origin, "Min corner (3,), m.")
      .def_property_readonly("resolution", &GridSnapshot::resolution, "Voxel edge, m.")
      .def_property_readonly("dims", &GridSnapshot::dims, "(nx, ny, nz).")
      .def_property_readonly("upper_corner", &GridSnapshot::upperCorner, "Max corner (3,), m.")
      .def_property_readonly(
          "states", [](py::object self) { return statesView(self.cast<GridSnapshot&>(), self); },
          "(nx, ny, nz) uint8 read-only view of the states (zero-copy; edit a copy and build a new "
          "GridSnapshot from it).")
      .def_property(
          "probabilities", &probabilitiesArray, &setProbabilitiesFrom,
          "(nx, ny, nz) float32 occupancy probabilities (a copy). A grid's snapshot carries "
          "each voxel's P = 1/(1 + exp(-L)) from its log-odds L, clamped as OctoMap does to "
          "[0.1192, 0.9707], 0.5 for unknown voxels; a snapshot built from states alone gives "
          "each state's default (free 0.1192, unknown 0.5, occupied 0.9707). Assign an array "
          "of that shape to set them, None to clear them.")
      .def_property_readonly("has_probabilities", &GridSnapshot::hasProbabilities,
                             "Whether per-voxel probabilities were set (else the defaults).")
      .def(
          "counts",
          [](const GridSnapshot& s) {
            auto c = s.counts();
            py::dict d;
            d["free"] = c[0];
            d["unknown"] = c[1];
            d["occupied"] = c[2];
            return d;
          },
          "Voxel counts inside the box: {'free': n, 'unknown': n, 'occupied': n}.")
      .def(
          "state_at",
          [](const GridSnapshot& s, const ArrayLike& p) {
            return s.stateAt(toFixed<3, 1>(p, "point"));
          },
          py::arg("point"), "State of the voxel holding a world point (3,), m.")
      .def(
          "center", [](const GridSnapshot& s, int i, int j, int k) { return s.center(i, j, k); },
          py::arg("i"), py::arg("j"), py::arg("k"), "World centre (3,) of voxel (i, j, k), m.")
      .def(
          "border_voxels",
          [](const GridSnapshot& s, VoxelState state) {
            const auto voxels = s.borderVoxels(state);
            py::array_t<int> out({static_cast<py::ssize_t>(voxels.size()), py::ssize_t(3)});
            auto w = out.mutable_unchecked<2>();
            for (std::size_t n = 0; n < voxels.size(); ++n)
              for (int a = 0; a < 3; ++a) w(n, a) = voxels[n][a];
            return out;
          },
          py::arg("state"),
          "Voxel coordinates (N, 3) int of the voxels in `state` that touch free space.")
      .def("__repr__", [](const GridSnapshot& s) {
        auto c = s.counts();
        return concat("GridSnapshot(dims=(", s.dims().x(), ", ", s.dims().y(), ", ", s.dims().z(),
                      "), resolution=", s.resolution(), ", free=", c[0], ", unknown=", c[1],
                      ", occupied=", c[2], ")");
      });

  py::class_<DistanceField> field(m, "DistanceField",
                                  "Distance (m) from a point to the nearest obstacle voxel.");
  py::enum_<DistanceField::Obstacles>(field, "Obstacles")
      .value("NON_FREE", DistanceField::Obstacles::NonFree)
      .value("OCCUPIED", DistanceField::Obstacles::Occupied);
  field
      .def(py::init<const GridSnapshot&, DistanceField::Obstacles, bool>(), py::arg("snapshot"),
           py::arg("obstacles") = DistanceField::Obstacles::NonFree,
           py::arg("include_ground") = true,
           "Exact Euclidean distance transform of `snapshot` (copied).")
      .def(
          "distance",
          [](const DistanceField& f, const ArrayLike& points) {
            auto rows = toRows(points, 3, "points");
            requireArg(rows.allFinite(), "DistanceField.distance: points hold NaN or infinity");
            py::array_t<double> out(rows.rows());
            auto w = out.mutable_unchecked<1>();
            for (Eigen::Index n = 0; n < rows.rows(); ++n)
              w(n) = f.distance(rows.row(n).transpose());
            return out;
          },
          py::arg("points"), "Distances (N,), m, of world points (N, 3) to the nearest obstacle.")
      .def(
          "gradient",
          [](const DistanceField& f, const ArrayLike& points) {
            auto rows = toRows(points, 3, "points");
            requireArg(rows.allFinite(), "DistanceField.gradient: points hold NaN or infinity");
            py::array_t<double> out({rows.rows(), Eigen::Index(3)});
            auto w = out.mutable_unchecked<2>();
            for (Eigen::Index n = 0; n < rows.rows(); ++n) {
              Eigen::Vector3d g;
              f.distance(rows.row(n).transpose(), &g);
              for (int a = 0; a < 3; ++a) w(n, a) = g[a];
            }
            return out;
          },
          py::arg("points"), "∂distance/∂p (N, 3) at world points (N, 3).");

  py::class_<Landmark>(m, "Landmark", R"doc(
A landmark (paper §II-C-1): a known occupied voxel seen in a view, with its outward unit normal
N_i (world) and pmin_i, the pixels it needs to count as visible (eq. 7).
)doc")
      .def(py::init([](int id, const ArrayLike& voxel, const ArrayLike& position,
                       const ArrayLike& normal, double minPixels, int viewIndex) {
             Landmark l;
             l.id = id;
             l.voxel = toFixed<3, 1>(voxel, "voxel").cast<int>();
             l.position = toFixed<3, 1>(position, "position");
             l.normal = toFixed<3, 1>(normal, "normal");
             requireArg(l.position.allFinite() && l.normal.allFinite() && l.normal.norm() > 0,
                        "landmark position and normal must be finite, the normal non-zero");
             l.normal.normalize();
             requireArg(std::isfinite(minPixels) && minPixels > 0, "min_pixels must be positive");
             l.minPixels = minPixels;
             l.viewIndex = viewIndex;
             return l;
           }),
           py::arg("id"), py::arg("voxel"), py::arg("position"), py::arg("normal"),
           py::arg("min_pixels") = 1.0, py::arg("view_index") = 0)
      .def_readwrite("id", &Landmark::id, "Index in the session's landmark list.")
      .def_readwrite("voxel", &Landmark::voxel, "(3,) int voxel coordinates in the snapshot.")
      .def_readwrite("position", &Landmark::position, "(3,) voxel centre, world, m.")
      .def_readwrite("normal", &Landmark::normal, "(3,) outward unit normal, world.")
      .def_readwrite("min_pixels", &Landmark::minPixels, "pmin_i, pixels.")
      .def_readwrite("view_index", &Landmark::viewIndex, "View where it was picked.")
      .def("__repr__", [](const Landmark& l) {
        return concat("Landmark(id=", l.id, ", voxel=[", l.voxel.transpose(),
                      "], min_pixels=", l.minPixels, ", view_index=", l.viewIndex, ")");
      });

  py::class_<OccupancyGrid>(m, "OccupancyGrid", R"doc(
OctoMap-backed occupancy grid over a region of interest (ROI), world frame, m.

The ROI is grown to whole voxels of OctoMap's lattice (boundaries at multiples of the
resolution) and starts at z = 0. Inside it a voxel is UNKNOWN until a ray updates it, then
OCCUPIED when its log-odds > 0 (p > 0.5), else FREE (OctoMap's default hit 0.7 / miss 0.4,
clamping 0.12–0.97). By default a voxel ever hit stays OCCUPIED (occupied_is_final). Outside the
ROI: z < 0 is the ground (OCCUPIED), the rest FREE. Dense log-odds over the ROI, mirrored into
an octomap::OcTree on save().
)doc")
      .def(py::init([](const ArrayLike& lo, const ArrayLike& hi, double r) {
             return OccupancyGrid(boxFrom(lo, hi), r);
           }),
           py::arg("roi_min"), py::arg("roi_max"), py::arg("resolution") = 0.1,
           "ROI corners (3,), m; resolution (m) > 0.")
      .def_static(
          "region_around",
          [](const Scene& s, double margin) {
            return boxTuple(OccupancyGrid::regionAround(s, margin));
          },
          py::arg("scene"), py::arg("margin") = 0.5,
          "(min (3,), max (3,)): the object's bounds grown by margin (m), z from 0.")
      .def_static(
          "for_scene",
          [](const Scene& s, double r, double margin) {
            return OccupancyGrid(OccupancyGrid::regionAround(s, margin), r);
          },
          py::arg("scene"), py::arg("resolution") = 0.1, py::arg("margin") = 0.5,
          "A grid over region_around(scene, margin).")
      .def_property_readonly("resolution", &OccupancyGrid::resolution, "Voxel edge, m.")
      .def_property_readonly("origin", &OccupancyGrid::origin, "ROI min corner (3,), m.")
      .def_property_readonly("dims", &OccupancyGrid::dims, "(nx, ny, nz).")
      .def_property_readonly(
          "region", [](const OccupancyGrid& g) { return boxTuple(g.region()); },
          "(min (3,), max (3,)) of the aligned ROI, m.")
      .def_property_readonly("num_voxels", &OccupancyGrid::numVoxels)
      .def(
          "require_contains",
          [](const OccupancyGrid& g, const ArrayLike& lo, const ArrayLike& hi) {
            g.requireContains(
                Eigen::AlignedBox3d(toFixed<3, 1>(lo, "min"), toFixed<3, 1>(hi, "max")));
          },
          py::arg("min"), py::arg("max"),
          "Raises ValueError unless the box [min, max] (m) lies inside the ROI (below z = 0 "
          "ignored).")
      .def_property("occupied_is_final", &OccupancyGrid::occupiedIsFinal,
                    &OccupancyGrid::setOccupiedIsFinal,
                    "True (default): a voxel ever hit stays occupied; False: plain log-odds.")
      .def_property("shadow_depth", &OccupancyGrid::shadowDepth, &OccupancyGrid::setShadowDepth,
                    "m (default 1.0, 0 = off, inf = to the region's edge): carve() leaves the "
                    "voxels this far behind "
                    "each object point alone unless the view hits them (surface hidden behind "
                    "surface, e.g. the back of a thin limb, is not made free).")
      .def_property("frustum_check", &OccupancyGrid::frustumCheck, &OccupancyGrid::setFrustumCheck,
                    "False (default); True: carve() gives no free update to voxels partly outside "
                    "the pyramid of the view's pixel rays.")
      .def(
          "carve",
          [](OccupancyGrid& g, const PointCloud& pc, const py::object& origin) {
            const Eigen::Vector3d o =
                origin.is_none() ? pc.origin : toFixed<3, 1>(origin, "sensor_origin");
            CarveStats c;
            {
              py::gil_scoped_release release;
              c = g.carve(pc, o);
            }
            return statsDict(c);
          },
          py::arg("cloud"), py::arg("sensor_origin") = py::none(),
          "Space carving of one view (rays from sensor_origin, default cloud.origin). Returns "
          "{'newly_free', 'newly_occupied', 'revealed', 'free_updates', 'occupied_updates', "
          "'rays', 'shadowed', 'partly_seen'}.")
      .def(
          "carve_with_octomap",
          [](OccupancyGrid& g, const PointCloud& pc, const py::object& origin) {
            const Eigen::Vector3d o =
                origin.is_none() ? pc.origin : toFixed<3, 1>(origin, "sensor_origin");
            CarveStats c;
            {
              py::gil_scoped_release release;
              c = g.carveWithOctomap(pc, o);
            }
            return statsDict(c);
          },
          py::arg("cloud"), py::arg("sensor_origin") = py::none(),
          "The same update through OctoMap's insertPointCloud (baseline, plain log-odds).")
      .def(
          "state",
          [](const OccupancyGrid& g, const ArrayLike& points) {
            auto rows = toRows(points, 3, "points");
            const UseGuard::Shared reading(g.useGuard());  // no carve meanwhile
            py::array_t<std::uint8_t> out(rows.rows());
            auto w = out.mutable_unchecked<1>();
            for (Eigen::Index n = 0; n < rows.rows(); ++n)
              w(n) = static_cast<std::uint8_t>(g.state(rows.row(n).transpose()));
            return out;
          },
          py::arg("points"),
          "States (N,) uint8 (0 free, 1 unknown, 2 occupied) of world points (N, 3), m.")
      .def("snapshot", &OccupancyGrid::snapshot,
           "Dense GridSnapshot over the ROI (same lattice), with each voxel's occupancy "
           "probability from its log-odds (`GridSnapshot.probabilities`).")
      .def(
          "log_odds",
          [](const OccupancyGrid& g) {
            const Eigen::Vector3i n = g.dims();
            py::array_t<float> out({n.x(), n.y(), n.z()});
            const UseGuard::Shared reading(g.useGuard());  // no carve meanwhile
            float* w = out.mutable_data();
            for (int i = 0; i < n.x(); ++i)
              for (int j = 0; j < n.y(); ++j)
                for (int k = 0; k < n.z(); ++k) *w++ = g.logOdds(i, j, k);
            return out;
          },
          "(nx, ny, nz) float32 log-odds (NaN = unknown), a copy.")
      .def(
          "counts", [](const OccupancyGrid& g) { return countsDict(g.counts()); },
          "{'free': n, 'unknown': n, 'occupied': n} inside the ROI.")
      .def_property_readonly("landmarks", &OccupancyGrid::landmarks, py::return_value_policy::copy,
                             "Every landmark picked on this grid (pick_landmarks), copies.")
      .def("save", &OccupancyGrid::save, py::arg("path"),
           "Write a .bt (binary, max-likelihood) or .ot (full log-odds) OctoMap file.")
      .def_static(
          "load",
          [](const std::string& path, const py::object& lo, const py::object& hi) {
            if (lo.is_none() != hi.is_none())
              throw std::invalid_argument("give both roi_min and roi_max, or neither");
            if (lo.is_none()) return OccupancyGrid::load(path);
            return OccupancyGrid::load(path, boxFrom(ArrayLike{lo}, ArrayLike{hi}));
          },
          py::arg("path"), py::arg("roi_min") = py::none(), py::arg("roi_max") = py::none(),
          "Read a .bt/.ot file over the given ROI (default: the tree's bounds). Missing file → "
          "RuntimeError; corrupt or not an OcTree → ValueError.")
      .def(
          "octree_leaf_count", [](const OccupancyGrid& g) { return g.octree().getNumLeafNodes(); },
          "Leaves of the synced OctoMap octree.")
      .def(
          "copy", [](const OccupancyGrid& g) { return OccupancyGrid(g); }, "A deep copy.")
      .def("__repr__", [](const OccupancyGrid& g) {
        const auto c = g.counts();
        return concat("OccupancyGrid(dims=(", g.dims().x(), ", ", g.dims().y(), ", ", g.dims().z(),
                      "), resolution=", g.resolution(), ", free=", c[0], ", unknown=", c[1],
                      ", occupied=", c[2], ")");
      });

  py::class_<SurfaceGroundTruth>(m, "SurfaceGroundTruth", R"doc(
The object's surface voxelised on a grid's lattice: voxels a triangle (moved 1 µm inwards)
overlaps and that touch the exterior (voxels connected to the ROI boundary without crossing the
surface). coverage = the fraction of them OCCUPIED.
)doc")
      .def(py::init<const TriangleMesh&, const OccupancyGrid&>(), py::arg("object"),
           py::arg("grid"), "Raises ValueError unless the object lies inside the grid's ROI.")
      .def_property_readonly("size", &SurfaceGroundTruth::size, "Number of surface voxels.")
      .def_property_readonly(
          "voxels",
          [](const SurfaceGroundTruth& t) {
            const auto& v = t.voxels();
            py::array_t<int> out({static_cast<py::ssize_t>(v.size()), py::ssize_t(3)});
            auto w = out.mutable_unchecked<2>();
            for (std::size_t n = 0; n < v.size(); ++n)
              for (int a = 0; a < 3; ++a) w(n, a) = v[n][a];
            return out;
          },
          "(N, 3) int surface voxel coordinates.")
      .def(
          "surface_mask",
          [](const SurfaceGroundTruth& t) {
            const Eigen::Vector3i n = t.dims();
            py::array_t<bool> out({n.x(), n.y(), n.z()});
            std::copy(t.surfaceMask().begin(), t.surfaceMask().end(), out.mutable_data());
            return out;
          },
          "(nx, ny, nz) bool.")
      .def(
          "intersected_mask",
          [](const SurfaceGroundTruth& t) {
            const Eigen::Vector3i n = t.dims();
            py::array_t<bool> out({n.x(), n.y(), n.z()});
            std::copy(t.intersectedMask().begin(), t.intersectedMask().end(), out.mutable_data());
            return out;
          },
          "(nx, ny, nz) bool: every voxel a triangle overlaps (buried ones included).")
      .def(
          "exterior_mask",
          [](const SurfaceGroundTruth& t) {
            const Eigen::Vector3i n = t.dims();
            py::array_t<bool> out({n.x(), n.y(), n.z()});
            std::copy(t.exteriorMask().begin(), t.exteriorMask().end(), out.mutable_data());
            return out;
          },
          "(nx, ny, nz) bool: space reachable from the ROI boundary.")
      .def(
          "coverage",
          [](const SurfaceGroundTruth& t, const py::object& g) {
            if (py::isinstance<OccupancyGrid>(g)) return t.coverage(g.cast<const OccupancyGrid&>());
            return t.coverage(g.cast<const GridSnapshot&>());
          },
          py::arg("grid"),
          "Fraction of surface voxels OCCUPIED in an OccupancyGrid or GridSnapshot.")
      .def(
          "exterior_unknown",
          [](const SurfaceGroundTruth& t, const py::object& g) {
            if (py::isinstance<OccupancyGrid>(g))
              return t.exteriorUnknown(g.cast<const OccupancyGrid&>().snapshot());
            return t.exteriorUnknown(g.cast<const GridSnapshot&>());
          },
          py::arg("grid"), "UNKNOWN voxels of the exterior (space still to clear).");

  m.def(
      "coverage",
      [](const TriangleMesh& object, const OccupancyGrid& g) {
        return SurfaceGroundTruth(object, g).coverage(g);
      },
      py::arg("object"), py::arg("grid"),
      "Surface coverage of `object` in `grid` (builds a SurfaceGroundTruth each call).");

  m.def(
      "pick_landmarks",
      [](OccupancyGrid& g, const PointCloud& view, const CameraPose& pose,
         const CameraIntrinsics& k, int count, std::uint64_t seed, int viewIndex,
         std::optional<int> firstId, double fraction) {
        LandmarkRequest request;
        request.count = count;
        request.seed = seed;
        request.viewIndex = viewIndex;
        request.firstId = firstId;
        request.pminFraction = fraction;
        py::gil_scoped_release release;
        return pickLandmarks(g, view, pose, k, request);
      },
      py::arg("grid"), py::arg("view"), py::arg("view_pose"), py::arg("intrinsics"), py::kw_only(),
      py::arg("count"), py::arg("seed"), py::arg("view_index") = 0,
      py::arg("first_id") = py::none(), py::arg("pmin_fraction") = 0.5, R"doc(
Landmarks (paper §II-C-1) of one carved view (grid/landmark_picking.h): `count` random OCCUPIED
voxels (seeded) hit by the object points of `view` (call after grid.carve(view)), excluding the
grid's earlier landmarks; normal = mean source-triangle normal facing the camera;
pmin = max(1, pmin_fraction·(fx·r/Z)·(fy·r/Z)·max(0.1, |N·u|)) with Z the voxel centre's depth in
view_pose. `intrinsics`: those of the visibility render (NbvPlanner.render_intrinsics), so that
pmin and the counted pixels share a unit. Ids from first_id (None: the grid's landmark count).
Appended to grid.landmarks and returned.)doc");

  bindOptions<ObservableOptions>(m, "ObservableOptions");

  m.def(
      "compute_observable_surface",
      [](const Scene& scene, const SurfaceGroundTruth& truth, const StereoCamera& camera,
         std::pair<double, double> zRange, std::pair<double, double> pitchRange, double dMin,
         const ObservableOptions& options) {
        const CameraConstraints limits{zRange.first, zRange.second, pitchRange.first,
                                       pitchRange.second, dMin};
        std::vector<std::uint8_t> mask;
        {
          py::gil_scoped_release release;
          mask = computeObservableSurface(scene, truth, camera, limits, options);
        }
        const Eigen::Vector3i n = truth.dims();
        py::array_t<std::uint8_t> out({n.x(), n.y(), n.z()});
        std::copy(mask.begin(), mask.end(), out.mutable_data());
        return out;
      },
      py::arg("scene"), py::arg("truth"), py::arg("camera"), py::kw_only(), py::arg("z_range"),
      py::arg("pitch_range"), py::arg("d_min"), py::arg("options") = ObservableOptions(),
      "Observable surface voxels (nx, ny, nz) uint8 mask over the truth's lattice "
      "(grid/observable_surface.h: first ray hit from a lattice of free camera positions at "
      "heights in z_range (m), within the stereo range and the elevations that a pitch in "
      "pitch_range (rad, positive down) puts in the image, at least d_min (m) from the object "
      "and obstacles): the NBV's constraints, e.g. z_range=(nbv.z_min, nbv.z_max).");
}

}  // namespace hnbv::python
