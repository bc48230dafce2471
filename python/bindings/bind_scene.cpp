// humanoid_nbv._core.scene: triangle meshes, scenes and the built-in reference scenes.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>

#include "humanoid_nbv/scene/scene.h"
#include "numpy_convert.h"

namespace hnbv::python {

namespace {

VerticesMatrix toVertices(const py::handle& object) {
  auto rows = toRows(object, 3, "vertices");
  return VerticesMatrix(rows);
}

FacesMatrix toFaces(const py::handle& object) {
  auto rows = toRows(object, 3, "faces");
  FacesMatrix f(rows.rows(), 3);
  for (Eigen::Index i = 0; i < rows.rows(); ++i)
    for (int c = 0; c < 3; ++c) {
      const double v = rows(i, c);
      requireArg(std::isfinite(v) && v == std::floor(v) && std::abs(v) < 2147483647.0,
                 "faces must hold integer vertex indices, got ", v, " at face ", i);
      f(i, c) = static_cast<int>(v);
    }
  return f;
}

Eigen::AlignedBox3d toBox(const py::handle& lo, const py::handle& hi) {
  return Eigen::AlignedBox3d(toFixed<3, 1>(lo, "min"), toFixed<3, 1>(hi, "max"));
}

template <typename Matrix>
py::array rowsView(const Matrix& m, py::handle owner) {
  using Scalar = typename Matrix::Scalar;
  const auto item = static_cast<py::ssize_t>(sizeof(Scalar));
  py::array a(py::dtype::of<Scalar>(), {static_cast<py::ssize_t>(m.rows()), py::ssize_t(3)},
              {item * 3, item}, m.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace

void bind_scene(py::module_ m) {
  m.doc() = "Scenes: the object's triangle mesh, obstacle boxes, built-in reference scenes.";

  py::class_<TriangleMesh>(m, "TriangleMesh", R"doc(
Triangle mesh in the world frame (metres): vertices (N, 3) float64 and faces (M, 3) int32
vertex indices. A face (a, b, c) has the normal (b − a) × (c − a) (counter-clockwise seen
from outside for the built-in shapes). Validated on construction: NaN/infinite coordinates,
out-of-range indices and degenerate (zero-area) faces raise ValueError.
)doc")
      .def(py::init([](const ArrayLike& v, const ArrayLike& f) {
             return TriangleMesh(toVertices(v), toFaces(f));
           }),
           py::arg("vertices"), py::arg("faces"),
           "vertices (N, 3) m, faces (M, 3) integer indices (both copied), validated.")
      .def_property_readonly(
          "vertices",
          [](py::object self) { return rowsView(self.cast<const TriangleMesh&>().vertices, self); },
          "(N, 3) float64, m, read-only view (zero-copy).")
      .def_property_readonly(
          "faces",
          [](py::object self) { return rowsView(self.cast<const TriangleMesh&>().faces, self); },
          "(M, 3) int32 vertex indices, read-only view (zero-copy).")
      .def_property_readonly("num_vertices", &TriangleMesh::numVertices)
      .def_property_readonly("num_faces", &TriangleMesh::numFaces)
      .def("validate", &TriangleMesh::validate, "Raises ValueError naming the first problem.")
      .def("face_normals", &TriangleMesh::faceNormals, "Unit face normals (M, 3).")
      .def(
          "bounds",
          [](const TriangleMesh& t) {
            const auto b = t.bounds();
            return py::make_tuple(Eigen::Vector3d(b.min()), Eigen::Vector3d(b.max()));
          },
          "(min (3,), max (3,)) corners of the axis-aligned bounds, m.")
      .def("area", &TriangleMesh::area, "Total area, m².")
      .def(
          "transformed",
          [](const TriangleMesh& t, const ArrayLike& matrix) {
            const Eigen::Matrix4d T = toFixed<4, 4>(matrix, "transform");
            requireArg(T.allFinite(), "transform holds NaN or infinity");
            Eigen::Isometry3d iso;
            iso.matrix() = T;
            return t.transformed(iso);
          },
          py::arg("transform"), "The mesh mapped by a 4×4 homogeneous transform (rigid).")
      .def(
          "translated",
          [](const TriangleMesh& t, const ArrayLike& offset) {
            const Eigen::Vector3d o = toFixed<3, 1>(offset, "offset");
            requireArg(o.allFinite(), "offset holds NaN or infinity");
            return t.translated(o);
          },
          py::arg("offset"), "The mesh moved by offset (3,), m.")
      .def_static("merge", &TriangleMesh::merge, py::arg("meshes"),
                  "One mesh holding all faces (indices shifted).")
      .def_static(
          "box",
          [](const ArrayLike& lo, const ArrayLike& hi) { return TriangleMesh::box(toBox(lo, hi)); },
          py::arg("min"), py::arg("max"), "Closed box (12 faces, outward normals).")
      .def_static(
          "sphere",
          [](const ArrayLike& c, double r, int s) {
            return TriangleMesh::sphere(toFixed<3, 1>(c, "center"), r, s);
          },
          py::arg("center"), py::arg("radius"), py::arg("subdivisions") = 2,
          "Icosphere with 20·4^subdivisions faces.")
      .def_static(
          "cylinder",
          [](const ArrayLike& base, double r, double h, int n) {
            return TriangleMesh::cylinder(toFixed<3, 1>(base, "base_center"), r, h, n);
          },
          py::arg("base_center"), py::arg("radius"), py::arg("height"), py::arg("segments") = 24,
          "Closed cylinder along +z from base_center.")
      .def("__repr__", [](const TriangleMesh& t) {
        return concat("TriangleMesh(num_vertices=", t.numVertices(), ", num_faces=", t.numFaces(),
                      ")");
      });

  py::class_<Scene>(m, "Scene", R"doc(
A scene: the object mesh to model (world frame, m), the implicit ground plane z = 0 and known
obstacle boxes (humanoid_nbv.core.ObstacleBox).
)doc")
      .def(py::init([](std::string name, const TriangleMesh& object, std::vector<ObstacleBox> obs) {
             Scene s{std::move(name), object, std::move(obs)};
             s.validate();
             return s;
           }),
           py::arg("name"), py::arg("object"), py::arg("obstacles") = std::vector<ObstacleBox>{},
           "Validated: the object must be a non-empty valid mesh.")
      .def_readonly("name", &Scene::name)
      .def_readonly("object", &Scene::object, "The object mesh.")
      .def_readonly("obstacles", &Scene::obstacles, py::return_value_policy::copy,
                    "List of ObstacleBox (copies).")
      .def(
          "object_bounds",
          [](const Scene& s) {
            const auto b = s.objectBounds();
            return py::make_tuple(Eigen::Vector3d(b.min()), Eigen::Vector3d(b.max()));
          },
          "(min (3,), max (3,)) of the object, m.")
      .def("__repr__", [](const Scene& s) {
        return concat("Scene(name='", s.name, "', faces=", s.object.numFaces(),
                      ", obstacles=", s.obstacles.size(), ")");
      });

  m.def("builtin_scene", &builtinScene, py::arg("name"), R"doc(
A built-in reference scene by name (see builtin_scene_names()); all centred on the origin in x, y
and standing on z = 0, faces 3 cm off the 0.1/0.05 m voxel lattices:
- 'house': 8.06 × 6.06 m footprint, 4.03 m walls 0.2 m thick, pitched roof up to 6.03 m, a door
  1.2 × 2.2 m in the front wall (y = −3.03, x ∈ [−0.6, 0.6]), windows 1 × 1 m (sill 1.2 m) in every
  wall, an interior wall at x ∈ [0.93, 1.13] from the front wall to y = 1.
- 'house_obstacle': the house plus a non-occluding low wall x ∈ [4.6, 6.2], y ∈ [−3.5, 3.5],
  z ∈ [0, 0.7] on the east (+x) side that keeps the robot's feet away from the east façade.
- 'sculpture': 3 m high, a base, four pillars, four arches, a column and a sphere.
- 'small': an L-shaped 0.8 × 0.6 × 1.03 m object for fast tests.
Unknown names raise ValueError listing the valid ones.
)doc");
  m.def("builtin_scene_names", &builtinSceneNames, "Names accepted by builtin_scene().");
}

}  // namespace hnbv::python
