// humanoid_nbv._core.sensor: exact CPU ray caster and the virtual stereo camera.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "humanoid_nbv/sensor/stereo.h"
#include "numpy_convert.h"
#include "options_binding.h"

namespace hnbv::python {

namespace {

template <typename T>
py::array imageView(const std::vector<T>& v, int h, int w, py::handle owner) {
  const auto item = static_cast<py::ssize_t>(sizeof(T));
  py::array a(py::dtype::of<T>(), {py::ssize_t(h), py::ssize_t(w)}, {item * w, item}, v.data(),
              owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

template <typename Matrix>
py::array rowsView(const Matrix& m, py::handle owner) {
  using Scalar = typename Matrix::Scalar;
  const auto item = static_cast<py::ssize_t>(sizeof(Scalar));
  const py::ssize_t cols = Matrix::ColsAtCompileTime;
  py::array a(py::dtype::of<Scalar>(), {static_cast<py::ssize_t>(m.rows()), cols},
              {item * cols, item}, m.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

template <typename T>
py::array vectorView(const std::vector<T>& v, py::handle owner) {
  py::array a(py::dtype::of<T>(), {static_cast<py::ssize_t>(v.size())},
              {static_cast<py::ssize_t>(sizeof(T))}, v.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// (h, w) array-like → values, row-major; shape error names `what`.
template <typename T>
std::vector<T> imageFrom(const py::handle& object, const char* what, int* h, int* w) {
  auto array = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(
      py::reinterpret_borrow<py::object>(object));
  requireArg(static_cast<bool>(array), what, " must be a numeric array of shape (h, w)");
  requireArg(array.ndim() == 2, what, " must have shape (h, w), got ", shapeString(array));
  requireArg(array.shape(0) > 0 && array.shape(1) > 0, what, " is empty: shape ",
             shapeString(array));
  *h = int(array.shape(0));
  *w = int(array.shape(1));
  return std::vector<T>(array.data(), array.data() + array.size());
}

}  // namespace

void bind_sensor(py::module_ m) {
  m.doc() = R"doc(Virtual stereo sensor: exact CPU ray casting (the sensor's only depth source;
no GL depth path), disparity d = f·b/Z with quantisation and seeded noise, world point clouds.
Image arrays are (h, w), row v, column u (u right, v down; see core.CameraIntrinsics).)doc";
  m.attr("NO_HIT") = kNoHit;
  m.attr("OBSTACLE_HIT") = kObstacleHit;
  m.attr("GROUND_HIT") = kGroundHit;

  bindOptions<StereoCamera>(m, "StereoCamera")
      .def(py::init([](const CameraIntrinsics& k, const py::kwargs& kwargs) {
             StereoCamera c;
             c.intrinsics = k;
             detail::applyValues(StereoCamera::table(), c, kwargs);
             c.validate();
             return c;
           }),
           py::arg("intrinsics"),
           "These intrinsics, then any field by keyword (baseline, min_range, ...).")
      .def_static("hrp2_default", &StereoCamera::hrp2Default,
                  "25° horizontal FOV at 320×240 (fx = fy ≈ 721.7 px), baseline 0.12 m, step 1/16 "
                  "px, no noise, range 0.3–10 m: the defaults.")
      .def_readwrite("intrinsics", &StereoCamera::intrinsics,
                     "Reference camera intrinsics (width, height, fov_deg describe them).")
      .def_property_readonly("focal_baseline", &StereoCamera::focalBaseline, "f·b, px·m");

  py::class_<DepthImage>(m, "DepthImage",
                         "Ray-cast depth of one view: Z along the optical axis (m, +inf: no hit).")
      .def_readonly("width", &DepthImage::width)
      .def_readonly("height", &DepthImage::height)
      .def_property_readonly(
          "depth",
          [](py::object self) {
            const auto& d = self.cast<const DepthImage&>();
            return imageView(d.depth, d.height, d.width, self);
          },
          "(h, w) float64 Z, m; +inf where nothing is hit (read-only view).")
      .def_property_readonly(
          "triangle_ids",
          [](py::object self) {
            const auto& d = self.cast<const DepthImage&>();
            return imageView(d.triangleIds, d.height, d.width, self);
          },
          "(h, w) int32: object face id ≥ 0, OBSTACLE_HIT, GROUND_HIT or NO_HIT.");

  py::class_<DisparityMap>(m, "DisparityMap", R"doc(
Disparity map (h, w), px: d > 0 measured; 0 = nothing within max_range (free ray); NaN = no
measurement (closer than min_range, or pushed out of range by noise).
)doc")
      .def(py::init([](const ArrayLike& disparity, const py::object& ids) {
             DisparityMap d;
             d.disparity = imageFrom<double>(disparity, "disparity", &d.height, &d.width);
             if (ids.is_none()) {
               d.triangleIds.assign(d.disparity.size(), kNoHit);
             } else {
               int h, w;
               d.triangleIds = imageFrom<int>(ids, "triangle_ids", &h, &w);
               requireArg(h == d.height && w == d.width,
                          "triangle_ids must have the disparity's shape");
             }
             return d;
           }),
           py::arg("disparity"), py::arg("triangle_ids") = py::none(),
           "From arrays (copied): disparity (h, w) px, triangle_ids (h, w) int or None.")
      .def_readonly("width", &DisparityMap::width)
      .def_readonly("height", &DisparityMap::height)
      .def_property_readonly(
          "disparity",
          [](py::object self) {
            const auto& d = self.cast<const DisparityMap&>();
            return imageView(d.disparity, d.height, d.width, self);
          },
          "(h, w) float64, px (read-only view).")
      .def_property_readonly(
          "triangle_ids",
          [](py::object self) {
            const auto& d = self.cast<const DisparityMap&>();
            return imageView(d.triangleIds, d.height, d.width, self);
          },
          "(h, w) int32 (read-only view).")
      .def("valid_count", &DisparityMap::validCount, "Pixels with d > 0.");

  py::class_<PointCloud>(m, "PointCloud", R"doc(
World-frame point cloud of one view (m). points (N, 3) with triangle_ids (N,), normals (N, 3)
(unit, turned to face the camera) and pixels (N, 2) (u, v); free_ray_ends (M, 3): the point at
Z = max_range on each ray that saw nothing — carving clears space from origin to each of them.
)doc")
      .def(py::init([](const ArrayLike& origin, const ArrayLike& points, const py::object& ids,
                       const py::object& freeEnds, double maxRange) {
             PointCloud pc;
             pc.origin = toFixed<3, 1>(origin, "origin");
             pc.points = toRows(points, 3, "points");
             requireArg(pc.origin.allFinite() && pc.points.allFinite(),
                        "origin and points must be finite");
             const auto n = pc.points.rows();
             if (ids.is_none()) {
               pc.triangleIds.assign(std::size_t(n), kNoHit);
             } else {
               pc.triangleIds = ids.cast<std::vector<int>>();
               requireArg(Eigen::Index(pc.triangleIds.size()) == n,
                          "triangle_ids must have one entry per point");
             }
             pc.normals.resize(n, 3);
             for (Eigen::Index i = 0; i < n; ++i) {
               const Eigen::Vector3d d = pc.points.row(i).transpose() - pc.origin;
               pc.normals.row(i) = d.norm() > 0 ? Eigen::Vector3d(-d.normalized()).transpose()
                                                : Eigen::RowVector3d(0, 0, 1);
             }
             pc.pixels = Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor>::Constant(n, 2, -1);
             if (!freeEnds.is_none()) pc.freeRayEnds = toRows(freeEnds, 3, "free_ray_ends");
             requireArg(pc.freeRayEnds.allFinite(), "free_ray_ends must be finite");
             pc.maxRange = maxRange;
             return pc;
           }),
           py::arg("origin"), py::arg("points"), py::arg("triangle_ids") = py::none(),
           py::arg("free_ray_ends") = py::none(), py::arg("max_range") = 0.0,
           "From arrays (copied); normals default to the reversed ray directions.")
      .def_readonly("origin", &PointCloud::origin, "Camera centre (3,), world, m.")
      .def_property_readonly(
          "points",
          [](py::object self) { return rowsView(self.cast<const PointCloud&>().points, self); },
          "(N, 3) float64 world points, m (read-only view).")
      .def_property_readonly(
          "normals",
          [](py::object self) { return rowsView(self.cast<const PointCloud&>().normals, self); },
          "(N, 3) unit normals facing the camera (read-only view).")
      .def_property_readonly(
          "pixels",
          [](py::object self) { return rowsView(self.cast<const PointCloud&>().pixels, self); },
          "(N, 2) int32 (u, v) (read-only view; −1 for clouds built from arrays).")
      .def_property_readonly(
          "triangle_ids",
          [](py::object self) {
            return vectorView(self.cast<const PointCloud&>().triangleIds, self);
          },
          "(N,) int32 source face ids (read-only view).")
      .def_property_readonly(
          "free_ray_ends",
          [](py::object self) {
            return rowsView(self.cast<const PointCloud&>().freeRayEnds, self);
          },
          "(M, 3) float64 ends of the rays that saw nothing within max_range (read-only view).")
      .def_readonly("max_range", &PointCloud::maxRange, "m")
      .def("__len__", &PointCloud::size)
      .def("__repr__", [](const PointCloud& p) {
        return concat("PointCloud(points=", p.size(), ", free_rays=", p.freeRayEnds.rows(), ")");
      });

  py::class_<RayCaster>(m, "RayCaster", R"doc(
Exact ray casting (Möller–Trumbore over a BVH) of a scene's object, its occluding obstacles and,
if include_ground, the ground plane z = 0.
)doc")
      .def(py::init<const Scene&, bool>(), py::arg("scene"), py::arg("include_ground") = true)
      .def(
          "cast",
          [](const RayCaster& c, const ArrayLike& origins, const ArrayLike& directions) {
            const auto o = toRows(origins, 3, "origins");
            const auto d = toRows(directions, 3, "directions");
            requireArg(o.rows() == d.rows() || o.rows() == 1,
                       "origins must have one row or as many rows as directions");
            py::array_t<double> dist(d.rows());
            py::array_t<int> ids(d.rows());
            auto wd = dist.mutable_unchecked<1>();
            auto wi = ids.mutable_unchecked<1>();
            for (Eigen::Index i = 0; i < d.rows(); ++i) {
              const RayHit h =
                  c.cast(o.row(o.rows() == 1 ? 0 : i).transpose(), d.row(i).transpose());
              wd(i) = h.distance;
              wi(i) = h.triangleId;
            }
            return py::make_tuple(dist, ids);
          },
          py::arg("origins"), py::arg("directions"),
          "First hits of rays origins (N, 3) or (1, 3) + t·directions (N, 3): (t (N,) in units of "
          "|direction|, +inf none; triangle ids (N,)).")
      .def("render", &RayCaster::render, py::arg("pose"), py::arg("intrinsics"),
           py::arg("threads") = 1, py::call_guard<py::gil_scoped_release>(),
           "DepthImage through every pixel centre of a camera at `pose`.")
      .def_property_readonly("num_object_triangles", &RayCaster::numObjectTriangles)
      .def_property_readonly("num_triangles", &RayCaster::numTriangles);

  m.def("to_disparity", &toDisparity, py::arg("depth"), py::arg("camera"), py::arg("seed") = 0,
        "d = f·b/Z, noise N(0, σ²) (seeded), rounded to the step; 0 beyond max_range, NaN closer "
        "than min_range or pushed out of range.");
  m.def(
      "to_point_cloud",
      [](const DisparityMap& d, const CameraPose& pose, const StereoCamera& cam,
         const TriangleMesh* mesh) { return toPointCloud(d, pose, cam, mesh); },
      py::arg("disparity"), py::arg("pose"), py::arg("camera"), py::arg("mesh") = nullptr,
      "Back-projection: Z = f·b/d through the pixel centre, world = C + R·p; normals from `mesh` "
      "(the scene object) when given.");

  py::class_<StereoSensor>(m, "StereoSensor", "A stereo camera and a ray caster of one scene.")
      .def(py::init<const Scene&, const StereoCamera&>(), py::arg("scene"),
           py::arg("camera") = StereoCamera::hrp2Default())
      .def_property_readonly("camera", &StereoSensor::camera, py::return_value_policy::copy)
      .def("depth", &StereoSensor::depth, py::arg("pose"), py::arg("threads") = 1,
           py::call_guard<py::gil_scoped_release>(), "threads: 1 or 2 (the same image)")
      .def("disparity", &StereoSensor::disparity, py::arg("pose"), py::arg("seed") = 0,
           py::arg("threads") = 1, py::call_guard<py::gil_scoped_release>())
      .def("capture", &StereoSensor::capture, py::arg("pose"), py::arg("seed") = 0,
           py::arg("threads") = 1, py::call_guard<py::gil_scoped_release>(),
           "Render, convert to disparity (seeded noise) and back-project: a PointCloud.");
}

}  // namespace hnbv::python
