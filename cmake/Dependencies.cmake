# Every third-party dependency of humanoid_nbv is found here, and only here.
# Each one is a Debian package; a missing one stops configuration with the package to install
# (scripts/setup.sh installs them all).
find_package(PkgConfig)
if(NOT PKG_CONFIG_FOUND)
  message(FATAL_ERROR "pkg-config not found: install the Debian package 'pkg-config' "
                      "(or run scripts/setup.sh)")
endif()

# hnbv_require_pkg(<target-suffix> <pkg-config module> <Debian package>)
# defines the imported target hnbv::dep::<target-suffix>.
function(hnbv_require_pkg name module debian_package)
  pkg_check_modules(HNBV_PC_${name} QUIET IMPORTED_TARGET GLOBAL ${module})
  if(NOT HNBV_PC_${name}_FOUND)
    message(FATAL_ERROR "humanoid_nbv needs ${name} (pkg-config module '${module}'), which was "
                        "not found: install the Debian package '${debian_package}' "
                        "(apt-get install ${debian_package}, or run scripts/setup.sh)")
  endif()
  add_library(hnbv::dep::${name} ALIAS PkgConfig::HNBV_PC_${name})
  message(STATUS "humanoid_nbv: ${name} ${HNBV_PC_${name}_VERSION}")
  set(HNBV_${name}_VERSION ${HNBV_PC_${name}_VERSION} PARENT_SCOPE)
endfunction()

hnbv_require_pkg(eigen eigen3 libeigen3-dev)
hnbv_require_pkg(nlopt nlopt libnlopt-dev)
hnbv_require_pkg(octomap octomap liboctomap-dev)
hnbv_require_pkg(ipopt ipopt coinor-libipopt-dev)
# Debian's ipopt.pc lists -llapack -lblas, whose unversioned .so links come only with
# liblapack-dev / libblas-dev (not pulled in by coinor-libipopt-dev). libipopt.so already
# depends on them itself, so the flags that did not resolve to a file are dropped.
get_target_property(_ipopt_libs PkgConfig::HNBV_PC_ipopt INTERFACE_LINK_LIBRARIES)
if(_ipopt_libs)
  list(FILTER _ipopt_libs EXCLUDE REGEX "^(-l)?(lapack|blas)$")
  set_target_properties(PkgConfig::HNBV_PC_ipopt PROPERTIES INTERFACE_LINK_LIBRARIES "${_ipopt_libs}")
endif()
hnbv_require_pkg(urdfdom urdfdom liburdfdom-dev)
# Collision meshes of robot descriptions (Collada .dae, STL, OBJ, PLY, ...).
hnbv_require_pkg(assimp assimp libassimp-dev)
# OSMesa is optional (libOSMesa is gone from Mesa 25.1 on): the renderer needs OSMesa or EGL.
if(HNBV_WITH_OSMESA)
  pkg_check_modules(HNBV_PC_osmesa QUIET IMPORTED_TARGET GLOBAL osmesa)
endif()
if(NOT HNBV_WITH_OSMESA)
  set(HNBV_HAVE_OSMESA OFF)
  message(STATUS "humanoid_nbv: OSMesa off (HNBV_WITH_OSMESA=OFF): EGL only")
elseif(HNBV_PC_osmesa_FOUND)
  add_library(hnbv::dep::osmesa ALIAS PkgConfig::HNBV_PC_osmesa)
  set(HNBV_HAVE_OSMESA ON)
  message(STATUS "humanoid_nbv: osmesa ${HNBV_PC_osmesa_VERSION}")
else()
  set(HNBV_HAVE_OSMESA OFF)
  message(STATUS "humanoid_nbv: OSMesa not found (Debian package 'libosmesa6-dev'): EGL only")
endif()
# The GL API itself (glDrawElements, ...) comes from libOpenGL through glvnd for EGL and from
# libOSMesa for OSMesa; both use the same headers.
hnbv_require_pkg(gl gl libgl-dev)

if(HNBV_WITH_EGL)
  pkg_check_modules(HNBV_PC_egl QUIET IMPORTED_TARGET GLOBAL egl)
  pkg_check_modules(HNBV_PC_opengl QUIET IMPORTED_TARGET GLOBAL opengl)
  if(HNBV_PC_egl_FOUND AND HNBV_PC_opengl_FOUND)
    add_library(hnbv::dep::egl ALIAS PkgConfig::HNBV_PC_egl)
    add_library(hnbv::dep::opengl ALIAS PkgConfig::HNBV_PC_opengl)
    message(STATUS "humanoid_nbv: EGL ${HNBV_PC_egl_VERSION} (second GL backend)")
  else()
    message(WARNING "EGL not found (Debian package 'libegl-dev'): building OSMesa only. "
                    "Pass -DHNBV_WITH_EGL=OFF to silence this.")
    set(HNBV_WITH_EGL OFF CACHE BOOL "" FORCE)
  endif()
endif()
if(NOT HNBV_HAVE_OSMESA AND NOT HNBV_WITH_EGL)
  message(FATAL_ERROR "humanoid_nbv needs an off-screen GL backend: install the Debian package "
                      "'libosmesa6-dev' (OSMesa) or 'libegl-dev' (EGL, with -DHNBV_WITH_EGL=ON)")
endif()

# OpenCV's feature detectors (issue 17, the registration stage's real-image path: ORB / SIFT
# from features2d on images from imgproc / core). Debian's per-module packages
# (libopencv-core-dev, libopencv-imgproc-dev, libopencv-features2d-dev, Debian 12 and 13) ship
# headers and libraries but no CMake config or pkg-config file (those come with the much larger
# libopencv-dev): its CMake config is used where it is installed, else the three libraries are
# found directly.
find_package(OpenCV 4 CONFIG QUIET COMPONENTS core imgproc features2d)
if(OpenCV_FOUND)
  add_library(hnbv::dep::opencv INTERFACE IMPORTED GLOBAL)
  target_link_libraries(hnbv::dep::opencv INTERFACE opencv_core opencv_imgproc opencv_features2d)
  message(STATUS "humanoid_nbv: OpenCV ${OpenCV_VERSION} (CMake config)")
else()
  find_path(HNBV_OPENCV_INCLUDE_DIR opencv2/features2d.hpp PATH_SUFFIXES opencv4)
  set(_hnbv_opencv_libs)
  set(_hnbv_opencv_missing)
  foreach(_module core imgproc features2d)
    find_library(HNBV_OPENCV_${_module}_LIBRARY opencv_${_module})
    if(HNBV_OPENCV_${_module}_LIBRARY)
      list(APPEND _hnbv_opencv_libs ${HNBV_OPENCV_${_module}_LIBRARY})
    else()
      list(APPEND _hnbv_opencv_missing "libopencv-${_module}-dev")
    endif()
  endforeach()
  if(NOT HNBV_OPENCV_INCLUDE_DIR)
    list(APPEND _hnbv_opencv_missing "libopencv-features2d-dev (opencv2/features2d.hpp)")
  endif()
  if(_hnbv_opencv_missing)
    list(REMOVE_DUPLICATES _hnbv_opencv_missing)
    list(JOIN _hnbv_opencv_missing ", " _hnbv_opencv_missing)
    message(FATAL_ERROR "humanoid_nbv needs OpenCV's core, imgproc and features2d modules (the "
                        "registration stage's feature path), which were not found: install the "
                        "Debian packages libopencv-core-dev libopencv-imgproc-dev "
                        "libopencv-features2d-dev (missing: ${_hnbv_opencv_missing}; or run "
                        "scripts/setup.sh)")
  endif()
  add_library(hnbv::dep::opencv INTERFACE IMPORTED GLOBAL)
  target_include_directories(hnbv::dep::opencv INTERFACE ${HNBV_OPENCV_INCLUDE_DIR})
  target_link_libraries(hnbv::dep::opencv INTERFACE ${_hnbv_opencv_libs})
  message(STATUS "humanoid_nbv: OpenCV (core, imgproc, features2d) in ${HNBV_OPENCV_INCLUDE_DIR}")
endif()

if(HNBV_BUILD_TESTS)
  find_package(GTest CONFIG QUIET)
  if(NOT GTest_FOUND)
    find_package(GTest QUIET)
  endif()
  if(NOT GTest_FOUND)
    message(FATAL_ERROR "GoogleTest not found: install the Debian package 'libgtest-dev' "
                        "(or pass -DHNBV_BUILD_TESTS=OFF)")
  endif()
endif()

if(HNBV_BUILD_PYTHON)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "pybind11 (CMake config) not found: install the Debian package "
                        "'pybind11-dev' (or run scripts/setup.sh)")
  endif()
  message(STATUS "humanoid_nbv: pybind11 ${pybind11_VERSION}")
endif()
