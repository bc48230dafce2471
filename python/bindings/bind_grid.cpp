// humanoid_nbv._core.grid: occupancy grid, planning snapshot, distance field.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "humanoid_nbv/grid/distance_field.h"
#include "humanoid_nbv/grid/snapshot.h"
#include "numpy_convert.h"

namespace hnbv::python {

namespace {

/// states (nx, ny, nz) uint8 array viewing the snapshot's memory (zero-copy, kept alive by
/// `owner`).
py::array statesView(GridSnapshot& s, py::handle owner) {
  const Eigen::Vector3i n = s.dims();
  const auto item = static_cast<py::ssize_t>(sizeof(VoxelState));
  return py::array(py::dtype::of<std::uint8_t>(), {n.x(), n.y(), n.z()},
                   {item * n.y() * n.z(), item * n.z(), item},
                   reinterpret_cast<std::uint8_t*>(s.mutableStates().data()), owner);
}

GridSnapshot snapshotFromArray(const ArrayLike& origin, double resolution,
                               const py::handle& states) {
  auto array = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(
      py::reinterpret_borrow<py::object>(states));
  requireArg(static_cast<bool>(array), "states must be an integer array of shape (nx, ny, nz)");
  requireArg(array.ndim() == 3, "states must have shape (nx, ny, nz), got ", shapeString(array));
  std::vector<VoxelState> values(static_cast<std::size_t>(array.size()));
  const std::uint8_t* data = array.data();
  for (std::size_t i = 0; i < values.size(); ++i) {
    requireArg(data[i] <= 2, "states must hold 0 (free), 1 (unknown) or 2 (occupied), got ",
               int(data[i]));
    values[i] = static_cast<VoxelState>(data[i]);
  }
  return {toFixed<3, 1>(origin, "origin"), resolution,
          Eigen::Vector3i(int(array.shape(0)), int(array.shape(1)), int(array.shape(2))),
          std::move(values)};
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
      .def(py::init(&snapshotFromArray), py::arg("origin"), py::arg("resolution"),
           py::arg("states"),
           "origin (3,) m, resolution r (m), states (nx, ny, nz) of 0 free / 1 unknown / 2 "
           "occupied (copied).")
      .def_property_readonly("origin", &GridSnapshot::origin, "Min corner (3,), m.")
      .def_property_readonly("resolution", &GridSnapshot::resolution, "Voxel edge, m.")
      .def_property_readonly("dims", &GridSnapshot::dims, "(nx, ny, nz).")
      .def_property_readonly("upper_corner", &GridSnapshot::upperCorner, "Max corner (3,), m.")
      .def_property_readonly(
          "states", [](py::object self) { return statesView(self.cast<GridSnapshot&>(), self); },
          "(nx, ny, nz) uint8 view of the states (zero-copy; writes change the snapshot).")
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
          "center",
          [](const GridSnapshot& s, int i, int j, int k) { return s.center(i, j, k); },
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
        return concat("GridSnapshot(dims=(", s.dims().x(), ", ", s.dims().y(), ", ",
                      s.dims().z(), "), resolution=", s.resolution(), ", free=", c[0],
                      ", unknown=", c[1], ", occupied=", c[2], ")");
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
}

}  // namespace hnbv::python
