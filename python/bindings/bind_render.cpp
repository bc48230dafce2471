// humanoid_nbv._core.render: the visibility counter (N_uv, unknown pixels, landmark pixels).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdlib>
#include <cstring>

#include "gl_probe.h"
#include "humanoid_nbv/render/gl_visibility_counter.h"
#include "humanoid_nbv/render/information_gain.h"
#include "humanoid_nbv/render/raycast_visibility_counter.h"
#include "numpy_convert.h"
#include "options_binding.h"

namespace hnbv::python {

namespace {

CameraPose toPose(const py::handle& pose) {
  const CameraPose p = py::isinstance<CameraPose>(pose)
                           ? pose.cast<CameraPose>()
                           : CameraPose::fromVector(toFixed<6, 1>(pose, "pose"));
  requireArg(p.vector().allFinite(), "pose holds NaN or infinity: ", p.toString());
  return p;
}

std::vector<CameraPose> toPoses(const ArrayLike& poses) {
  const auto rows = toRows(poses, 6, "poses");
  std::vector<CameraPose> out;
  out.reserve(static_cast<std::size_t>(rows.rows()));
  requireArg(rows.allFinite(), "poses hold NaN or infinity");
  for (Eigen::Index n = 0; n < rows.rows(); ++n)
    out.push_back(CameraPose::fromVector(rows.row(n).transpose()));
  return out;
}

py::dict batchDict(const std::vector<VisibilityCounts>& counts, std::size_t landmarks) {
  const auto k = static_cast<py::ssize_t>(counts.size());
  py::array_t<std::int64_t> voxels(k), pixels(k);
  py::array_t<std::int32_t> lm({k, static_cast<py::ssize_t>(landmarks)});
  auto v = voxels.mutable_unchecked<1>();
  auto p = pixels.mutable_unchecked<1>();
  auto l = lm.mutable_unchecked<2>();
  for (py::ssize_t n = 0; n < k; ++n) {
    v(n) = counts[n].unknownVoxels;
    p(n) = counts[n].unknownPixels;
    for (std::size_t j = 0; j < landmarks; ++j)
      l(n, static_cast<py::ssize_t>(j)) =
          j < counts[n].landmarkPixels.size() ? counts[n].landmarkPixels[j] : 0;
  }
  py::dict d;
  d["unknown_voxels"] = voxels;
  d["unknown_pixels"] = pixels;
  d["landmark_pixels"] = lm;
  return d;
}

py::array_t<int> voxelRows(const VoxelIds& ids, const std::vector<std::int64_t>& idList) {
  py::array_t<int> out({static_cast<py::ssize_t>(idList.size()), py::ssize_t(3)});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t n = 0; n < idList.size(); ++n) {
    requireArg(idList[n] >= 0 && idList[n] < ids.idCount(), "id ", idList[n], " out of range");
    const Eigen::Vector3i v = ids.voxelCoordsOfId(static_cast<std::uint32_t>(idList[n]));
    for (int a = 0; a < 3; ++a) w(static_cast<py::ssize_t>(n), a) = v[a];
  }
  return out;
}

/// The sorted ids of the unknown voxels `c` sees from `pose` (a CameraPose or (6,)), counted
/// with the GIL released.
std::vector<std::int64_t> visibleUnknownIdsAt(VisibilityCounter& c, const py::object& pose) {
  const CameraPose p = toPose(pose);
  py::gil_scoped_release release;
  return c.visibleUnknownIds(p);
}

// Serialised counter inputs for worker processes (ParallelCounter): snapshot, landmarks,
// intrinsics and options as one bytes object, whatever binds those types.
template <typename T>
void put(std::string& s, const T& v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
T get(const std::string& s, std::size_t& at) {
  requireArg(at + sizeof(T) <= s.size(), "truncated counter inputs");
  T v;
  std::memcpy(&v, s.data() + at, sizeof(T));
  at += sizeof(T);
  return v;
}
constexpr std::uint32_t kPackMagic = 0x484e4256;  // "HNBV"

py::bytes packInputs(const GridSnapshot& s, const std::vector<Landmark>& landmarks,
                     const CameraIntrinsics& k, const RenderOptions& o) {
  std::string b;
  put(b, kPackMagic);
  for (int a = 0; a < 3; ++a) put(b, s.origin()[a]);
  put(b, s.resolution());
  for (int a = 0; a < 3; ++a) put(b, s.dims()[a]);
  b.append(reinterpret_cast<const char*>(s.states().data()), s.states().size());
  put(b, static_cast<std::uint64_t>(landmarks.size()));
  for (const Landmark& l : landmarks) {
    put(b, l.id);
    for (int a = 0; a < 3; ++a) put(b, l.voxel[a]);
    for (int a = 0; a < 3; ++a) put(b, l.position[a]);
    for (int a = 0; a < 3; ++a) put(b, l.normal[a]);
    put(b, l.minPixels);
    put(b, l.viewIndex);
  }
  put(b, k.width);
  put(b, k.height);
  put(b, k.fx);
  put(b, k.fy);
  put(b, k.cx);
  put(b, k.cy);
  put(b, o.width.value_or(0));  // 0: None (valid values are ≥ 1)
  put(b, o.height.value_or(0));
  put(b, o.scale.value_or(0.0));  // 0: None (valid values are > 0)
  put(b, o.nearPlane);
  put(b, o.farPlane.value_or(0.0));
  return py::bytes(b);
}

std::unique_ptr<VisibilityCounter> counterFromPacked(const py::bytes& data,
                                                     const std::string& backend) {
  const std::string b = data;
  std::size_t at = 0;
  requireArg(get<std::uint32_t>(b, at) == kPackMagic, "not a packed counter input");
  Eigen::Vector3d origin;
  for (int a = 0; a < 3; ++a) origin[a] = get<double>(b, at);
  const double r = get<double>(b, at);
  Eigen::Vector3i dims;
  for (int a = 0; a < 3; ++a) dims[a] = get<int>(b, at);
  const std::size_t n = static_cast<std::size_t>(dims.x()) * dims.y() * dims.z();
  requireArg(at + n <= b.size(), "truncated counter inputs");
  std::vector<VoxelState> states(n);
  std::memcpy(states.data(), b.data() + at, n);
  at += n;
  GridSnapshot s(origin, r, dims, std::move(states));
  std::vector<Landmark> landmarks(get<std::uint64_t>(b, at));
  for (Landmark& l : landmarks) {
    l.id = get<int>(b, at);
    for (int a = 0; a < 3; ++a) l.voxel[a] = get<int>(b, at);
    for (int a = 0; a < 3; ++a) l.position[a] = get<double>(b, at);
    for (int a = 0; a < 3; ++a) l.normal[a] = get<double>(b, at);
    l.minPixels = get<double>(b, at);
    l.viewIndex = get<int>(b, at);
  }
  CameraIntrinsics k;
  k.width = get<int>(b, at);
  k.height = get<int>(b, at);
  k.fx = get<double>(b, at);
  k.fy = get<double>(b, at);
  k.cx = get<double>(b, at);
  k.cy = get<double>(b, at);
  RenderOptions o;
  if (const int w = get<int>(b, at); w > 0) o.width = w;
  if (const int h = get<int>(b, at); h > 0) o.height = h;
  if (const double scale = get<double>(b, at); scale > 0) o.scale = scale;
  o.nearPlane = get<double>(b, at);
  if (const double far = get<double>(b, at); far > 0) o.farPlane = far;
  return makeVisibilityCounter(backend, s, landmarks, k, o);
}

}  // namespace

void bind_render(py::module_ m) {
  m.doc() =
      R"doc(Visibility counter (paper §II-A): N_uv, unknown pixels and landmark pixels per pose.

Backends: 'osmesa' and 'egl' (GL renders of the faces bordering free space, ids as colours),
'raycast' (exact Amanatides–Woo at pixel centres, the reference); 'gl' picks the GL default (environment variable HNBV_GL = osmesa | egl).
)doc";

  py::enum_<GLBackend>(m, "GLBackend", "Off-screen GL backend.")
      .value("OSMESA", GLBackend::OSMesa)
      .value("EGL", GLBackend::EGL);
  m.def(
      "default_gl_backend",
      [] {
        // Unless HNBV_GL names the backend, it starts a context to choose: probe the drivers
        // first.
        const char* named = std::getenv("HNBV_GL");
        if (!named || !*named) guardGL("gl");
        return defaultGLBackend();
      },
      "The GL backend named by HNBV_GL ('osmesa' | 'egl'); unset: OSMesa if it starts, else "
      "EGL. RuntimeError if none starts.");
  m.def("gl_backend_compiled", &isGLBackendCompiled, py::arg("backend"),
        "Whether the backend was compiled into this build.");
  m.def("disable_gl_backend", &disableGLBackend, py::arg("backend"), py::arg("why"),
        "Switch a GL backend off in this process: its contexts then raise RuntimeError "
        "'<name> disabled: <why>' and the default skips it (render.isolate_gl does this after "
        "a failed probe).");
  m.def("enable_gl_backend", &enableGLBackend, py::arg("backend"),
        "Undo disable_gl_backend (tests).");
  m.def("gl_backend_disabled_reason", &glBackendDisabledReason, py::arg("backend"),
        "Why the backend was switched off, '' when it is not.");
  m.def(
      "gl_renderer",
      [](GLBackend backend) {
        py::gil_scoped_release release;
        GLContext context(backend, 1, 1);
        return context.renderer();
      },
      py::arg("backend"),
      "Start a 1×1 context of `backend` and return its 'vendor / renderer / version' string "
      "(RuntimeError saying why if it cannot start).");

  bindOptions<RenderOptions>(m, "RenderOptions")
      .def(py::init([](int width, int height) {
             RenderOptions o;
             o.width = width;
             o.height = height;
             o.validate();
             return o;
           }),
           py::arg("width"), py::arg("height"), "width × height pixels, the rest by default.")
      .def("render_intrinsics", &RenderOptions::renderIntrinsics, py::arg("sensor"),
           "The intrinsics used for rendering: the sensor's, rescaled.");

  py::enum_<GainMetric>(m, "GainMetric",
                        "Volumetric information-gain metrics (docs/information_gain.md).")
      .value("NONE", GainMetric::None)
      .value("OCCLUSION_AWARE", GainMetric::OcclusionAware)
      .value("UNOBSERVED_VOXEL", GainMetric::UnobservedVoxel)
      .value("REAR_SIDE_VOXEL", GainMetric::RearSideVoxel)
      .value("REAR_SIDE_ENTROPY", GainMetric::RearSideEntropy)
      .value("PROXIMITY_COUNT", GainMetric::ProximityCount)
      .value("AVERAGE_ENTROPY", GainMetric::AverageEntropy)
      .value("VASQUEZ_GOMEZ", GainMetric::VasquezGomez)
      .value("KRIEGEL", GainMetric::Kriegel);

  py::class_<GainOptions>(m, "GainOptions", "Parameters of the information-gain metrics.")
      .def(py::init([](double proximityDistance, double vgOccupied, double vgOccplane) {
             GainOptions g;
             g.proximityDistance = proximityDistance;
             g.vgOccupiedTarget = vgOccupied;
             g.vgOccplaneTarget = vgOccplane;
             g.validate();
             return g;
           }),
           py::arg("proximity_distance") = GainOptions{}.proximityDistance,
           py::arg("vg_occupied_target") = GainOptions{}.vgOccupiedTarget,
           py::arg("vg_occplane_target") = GainOptions{}.vgOccplaneTarget,
           "ValueError naming a bad field.")
      .def_readonly("proximity_distance", &GainOptions::proximityDistance,
                    "D of the proximity count, m.")
      .def_readonly("vg_occupied_target", &GainOptions::vgOccupiedTarget, "α_o of the area factor.")
      .def_readonly("vg_occplane_target", &GainOptions::vgOccplaneTarget,
                    "α_p of the area factor.");

  py::class_<VisibilityCounts>(m, "VisibilityCounts", "What one view sees.")
      .def_readonly("gain_metric", &VisibilityCounts::gainMetric,
                    "The metric `gain` holds (GainMetric.NONE for plain backends).")
      .def_readonly("gain", &VisibilityCounts::gain, "That metric's value at the pose.")
      .def_readonly("unknown_voxels", &VisibilityCounts::unknownVoxels,
                    "N_uv: distinct unknown voxels visible.")
      .def_readonly("unknown_pixels", &VisibilityCounts::unknownPixels,
                    "Pixels showing an unknown voxel.")
      .def_property_readonly(
          "landmark_pixels",
          [](const VisibilityCounts& c) {
            py::array_t<std::int32_t> a(static_cast<py::ssize_t>(c.landmarkPixels.size()));
            std::copy(c.landmarkPixels.begin(), c.landmarkPixels.end(), a.mutable_data());
            return a;
          },
          "pv_i (L,) int32, indexed like the landmark list.")
      .def("__repr__", [](const VisibilityCounts& c) {
        std::string lm;
        for (std::size_t i = 0; i < c.landmarkPixels.size(); ++i)
          lm += (i ? ", " : "") + std::to_string(c.landmarkPixels[i]);
        return concat("VisibilityCounts(unknown_voxels=", c.unknownVoxels,
                      ", unknown_pixels=", c.unknownPixels, ", landmark_pixels=[", lm, "])");
      });

  py::class_<VoxelIds>(m, "VoxelIds", R"doc(
Id numbering of one snapshot, shared by every backend: 0 = nothing / known occupied; 1 … L =
landmark voxels (landmarks sharing a voxel share an id); an unknown voxel with linear index n
(C order, GridSnapshot) has id L + 1 + n.
)doc")
      .def_property_readonly("id_count", &VoxelIds::idCount, "Largest id + 1.")
      .def_property_readonly("landmark_id_count", &VoxelIds::landmarkIdCount)
      .def_property_readonly("unknown_id_base", &VoxelIds::unknownIdBase,
                             "Id of unknown voxel 0: unknown voxel with linear index n has id "
                             "unknown_id_base + n.")
      .def(
          "id_of_landmark",
          [](const VoxelIds& ids, std::int64_t landmark) {
            requireArg(landmark >= 0 && landmark < static_cast<std::int64_t>(ids.landmarkCount()),
                       "landmark index ", landmark, " out of range [0, ", ids.landmarkCount(), ")");
            return ids.idOfLandmark(static_cast<std::size_t>(landmark));
          },
          py::arg("landmark"), "The id of landmark number `landmark` (index in the list).")
      .def(
          "voxels_of_ids",
          [](const VoxelIds& ids, const std::vector<std::int64_t>& list) {
            return voxelRows(ids, list);
          },
          py::arg("ids"), "Voxel coordinates (N, 3) int of non-zero ids (N,).")
      .def(
          "ids_of_voxels",
          [](const VoxelIds& ids, const GridSnapshot& s, const ArrayLike& voxels) {
            const auto rows = toRows(voxels, 3, "voxels");
            py::array_t<std::uint32_t> out(rows.rows());
            auto w = out.mutable_unchecked<1>();
            for (Eigen::Index n = 0; n < rows.rows(); ++n) {
              const int i = int(rows(n, 0)), j = int(rows(n, 1)), k = int(rows(n, 2));
              w(n) = s.contains(i, j, k) ? ids.idOfVoxel(s.index(i, j, k), s.state(i, j, k)) : 0u;
            }
            return out;
          },
          py::arg("snapshot"), py::arg("voxels"),
          "Ids (N,) uint32 of voxels (N, 3) of `snapshot` (0 when they have none).");

  py::class_<VoxelFaceMesh>(m, "VoxelFaceMesh", R"doc(
Faces of the snapshot that border free space, one quad each with its voxel's id, grouped in 8³
blocks: what the GL backends draw. Memory grows with the border, not with the volume.
)doc")
      .def(py::init<const GridSnapshot&, const std::vector<Landmark>&>(), py::arg("snapshot"),
           py::arg("landmarks") = std::vector<Landmark>{})
      .def_property_readonly("face_count", &VoxelFaceMesh::faceCount, "Quads (merged).")
      .def_readonly("voxel_faces", &VoxelFaceMesh::voxelFaces,
                    "Voxel faces bordering free space (before merging).")
      .def_property_readonly("block_count",
                             [](const VoxelFaceMesh& mesh) { return mesh.blocks.size(); })
      .def_property_readonly("byte_size", &VoxelFaceMesh::byteSize, "Bytes held.")
      .def_readonly("ids", &VoxelFaceMesh::ids);

  py::class_<VisibilityCounter> base(m, "VisibilityCounter", R"doc(
Interface of every backend, bound to one snapshot and its landmarks. Poses: CameraPose or
(x, y, z, θx, θy, θz) (6,). Visible = the first voxel face that the ray through a pixel centre
crosses from a free voxel into a non-free one, at depth in [near, far].
)doc");
  base.def(
          "count",
          [](VisibilityCounter& c, const py::object& pose) {
            const CameraPose p = toPose(pose);
            py::gil_scoped_release release;
            return c.count(p);
          },
          py::arg("pose"), "Counts of one view.")
      .def(
          "count_batch",
          [](VisibilityCounter& c, const ArrayLike& poses) {
            const std::vector<CameraPose> list = toPoses(poses);
            std::vector<VisibilityCounts> counts;
            {
              py::gil_scoped_release release;
              counts = countBatch(c, list);
            }
            const std::size_t landmarks = counts.empty() ? 0 : counts[0].landmarkPixels.size();
            return batchDict(counts, landmarks);
          },
          py::arg("poses"),
          "Counts of K poses (K, 6) in one call, GIL released: {'unknown_voxels': (K,) int64, "
          "'unknown_pixels': (K,) int64, 'landmark_pixels': (K, L) int32}.")
      .def_property_readonly("backend_name", &VisibilityCounter::backendName)
      .def(
          "render_ids",
          [](VisibilityCounter& c, const py::object& pose) {
            const CameraPose p = toPose(pose);
            IdImage image;
            {
              py::gil_scoped_release release;
              image = c.renderIds(p);
            }
            py::array_t<std::uint32_t> out({image.height, image.width});
            std::copy(image.ids.begin(), image.ids.end(), out.mutable_data());
            return out;
          },
          py::arg("pose"), "Id image (H, W) uint32, row 0 the top row (see VoxelIds).")
      .def(
          "visible_unknown_ids",
          [](VisibilityCounter& c, const py::object& pose) {
            const std::vector<std::int64_t> ids = visibleUnknownIdsAt(c, pose);
            py::array_t<std::int64_t> out(static_cast<py::ssize_t>(ids.size()));
            std::copy(ids.begin(), ids.end(), out.mutable_data());
            return out;
          },
          py::arg("pose"), "Sorted ids (N,) int64 of the distinct unknown voxels visible.")
      .def(
          "visible_unknown_voxels",
          [](VisibilityCounter& c, const py::object& pose) {
            return voxelRows(c.voxelIds(), visibleUnknownIdsAt(c, pose));
          },
          py::arg("pose"), "Voxel coordinates (N, 3) int of the visible unknown voxels.")
      .def_property_readonly(
          "voxel_ids", [](const VisibilityCounter& c) -> const VoxelIds& { return c.voxelIds(); },
          py::return_value_policy::reference_internal, "The id numbering.");

  py::class_<GLVisibilityCounter, VisibilityCounter>(m, "GLVisibilityCounter", R"doc(
GL backend: renders the VoxelFaceMesh off screen (one context per counter) with ids as colours
and counts distinct ids with a stamp array. One process renders on one core (llvmpipe): use
ParallelCounter (processes) for both.
)doc")
      .def(py::init([](const GridSnapshot& s, const std::vector<Landmark>& l,
                       const CameraIntrinsics& k, const RenderOptions& o,
                       std::optional<GLBackend> backend) {
             guardGL(backend ? toString(*backend) : std::string("gl"));
             const GLBackend b = backend ? *backend : defaultGLBackend();
             py::gil_scoped_release release;
             return std::make_unique<GLVisibilityCounter>(s, l, k, o, b);
           }),
           py::arg("snapshot"), py::arg("landmarks"), py::arg("intrinsics"),
           py::arg("options") = RenderOptions{}, py::arg("backend") = py::none(),
           "Builds the face mesh of `snapshot` and starts a context of `backend` (default: "
           "default_gl_backend()). `intrinsics`: the sensor's, rescaled to `options`.")
      .def_property_readonly("backend", &GLVisibilityCounter::backend)
      .def_property_readonly("renderer", &GLVisibilityCounter::renderer,
                             "GL vendor / renderer / version.")
      .def_property_readonly("intrinsics", &GLVisibilityCounter::intrinsics,
                             "Render intrinsics (rescaled).")
      .def_property_readonly("mesh_bytes",
                             [](const GLVisibilityCounter& c) { return c.mesh().byteSize(); })
      .def_property_readonly("face_count",
                             [](const GLVisibilityCounter& c) { return c.mesh().faceCount(); })
      .def_property_readonly("last_submitted_faces", &GLVisibilityCounter::lastSubmittedFaces,
                             "Faces drawn by the last render after block culling.");

  py::class_<RaycastVisibilityCounter, VisibilityCounter>(m, "RaycastVisibilityCounter", R"doc(
Exact reference: Amanatides–Woo through the snapshot at every pixel centre (ties at voxel edges
and corners step x, then y, then z).
)doc")
      .def(py::init<const GridSnapshot&, const std::vector<Landmark>&, const CameraIntrinsics&,
                    RenderOptions>(),
           py::arg("snapshot"), py::arg("landmarks"), py::arg("intrinsics"),
           py::arg("options") = RenderOptions{})
      .def_property_readonly("intrinsics", &RaycastVisibilityCounter::intrinsics);

  m.def("visibility_backend_names", &visibilityBackendNames,
        "Backend names for make_visibility_counter.");
  m.def(
      "make_visibility_counter",
      [](const std::string& backend, const GridSnapshot& s, const std::vector<Landmark>& l,
         const CameraIntrinsics& k, const RenderOptions& o) {
        guardGL(backend);
        py::gil_scoped_release release;
        return makeVisibilityCounter(backend, s, l, k, o);
      },
      py::arg("backend"), py::arg("snapshot"), py::arg("landmarks"), py::arg("intrinsics"),
      py::arg("options") = RenderOptions{},
      "A counter of the named backend: 'gl' (default GL, falling back to the other), 'osmesa', "
      "'egl', 'raycast'. ValueError for another name, RuntimeError when GL cannot start "
      "(saying what was tried).");
  py::class_<InformationGainCounter, VisibilityCounter>(m, "InformationGainCounter", R"doc(
A visibility counter whose counts also hold one information-gain metric (counts.gain): N_uv and
the landmark pixels from the inner backend, the metric from the exact reference engine or the
fast one (docs/information_gain.md). Make it with make_gain_counter.
)doc")
      .def_property_readonly("metric", &InformationGainCounter::metric)
      .def(
          "gains",
          [](InformationGainCounter& c, const py::object& pose) {
            const CameraPose p = toPose(pose);
            GainValues g;
            {
              py::gil_scoped_release release;
              g = c.gains(p);
            }
            py::dict d;
            for (int i = 0; i < 8; ++i) d[toString(static_cast<GainMetric>(i))] = g.value[i];
            d["vg_occupied"] = g.vgOccupied;
            d["vg_occplane"] = g.vgOccplane;
            d["vg_unobserved"] = g.vgUnobserved;
            d["voxel_visits"] = g.voxelVisits;
            return d;
          },
          py::arg("pose"),
          "Every metric at `pose` from one traversal: {name: value} for the eight metrics, plus "
          "VG's ray classes (vg_occupied, vg_occplane, vg_unobserved) and voxel_visits.");
  m.def("gain_metric_names", &gainMetricNames, "The eight metrics' names, in GainMetric order.");
  m.def(
      "make_gain_counter",
      [](const py::object& metric, const std::string& backend, const GridSnapshot& s,
         const std::vector<Landmark>& l, const CameraIntrinsics& k, const RenderOptions& o,
         const std::string& implementation, const GainOptions& g) {
        const GainMetric mm = py::isinstance<py::str>(metric)
                                  ? gainMetricFromString(metric.cast<std::string>())
                                  : metric.cast<GainMetric>();
        const GainImplementation impl = gainImplementationFromString(implementation);
        guardGL(backend);
        py::gil_scoped_release release;
        return makeGainCounter(mm, backend, s, l, k, o, impl, g);
      },
      py::arg("metric"), py::arg("backend"), py::arg("snapshot"), py::arg("landmarks"),
      py::arg("intrinsics"), py::arg("options") = RenderOptions{},
      py::arg("implementation") = "fast", py::arg("gain_options") = GainOptions{},
      "An InformationGainCounter: metric (GainMetric or its name: 'occlusion_aware', 'oa', ...), "
      "backend as make_visibility_counter's (N_uv and landmarks), implementation 'fast' or "
      "'reference'. ValueError for a bad name.");
  m.def("_pack_counter_inputs", &packInputs, py::arg("snapshot"), py::arg("landmarks"),
        py::arg("intrinsics"), py::arg("options"),
        "Serialised inputs of a counter, for worker processes.");
  m.def(
      "_counter_from_packed",
      [](const py::bytes& data, const std::string& backend) {
        guardGL(backend);  // in a worker: its parent's probe, passed down (GL_PROBED_ENV)
        return counterFromPacked(data, backend);
      },
      py::arg("data"), py::arg("backend"), "A counter from _pack_counter_inputs() bytes.");
}

}  // namespace hnbv::python
