# The extension humanoid_nbv._core: one submodule per pipeline stage, bound in bind_<stage>.cpp.
# A stage is bound when both its library and its bind file exist (see bind_stages.h.in).
get_property(_built_stages GLOBAL PROPERTY HNBV_BUILT_STAGES)
set(_bind_sources module.cpp)
set(_stage_libs)
set(HNBV_BIND_DECLARATIONS "")
set(HNBV_BIND_CALLS "")
foreach(stage IN LISTS HNBV_STAGES)
  if(stage IN_LIST _built_stages AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bind_${stage}.cpp)
    list(APPEND _bind_sources bind_${stage}.cpp)
    list(APPEND _stage_libs hnbv::${stage})
    string(APPEND HNBV_BIND_DECLARATIONS "void bind_${stage}(pybind11::module_ m);\n")
    string(APPEND HNBV_BIND_CALLS "  X(${stage}) \\\n")
  endif()
endforeach()
configure_file(bind_stages.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/bind_stages.h @ONLY)

pybind11_add_module(_core MODULE ${_bind_sources})
target_include_directories(_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                         ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(_core PRIVATE ${_stage_libs} hnbv::options)
target_compile_definitions(_core PRIVATE HNBV_VERSION="${PROJECT_VERSION}")

# Development layout: build/<preset>/python/humanoid_nbv holds links to the package's sources
# and the freshly built extension, so `PYTHONPATH=build/<preset>/python pytest` needs no install.
set(_dev_package ${CMAKE_BINARY_DIR}/python/humanoid_nbv)
file(GLOB_RECURSE _package_files CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/python/humanoid_nbv
     ${PROJECT_SOURCE_DIR}/python/humanoid_nbv/*)
foreach(_file IN LISTS _package_files)
  if(_file MATCHES "__pycache__|\\.so$")
    continue()
  endif()
  get_filename_component(_dir ${_dev_package}/${_file} DIRECTORY)
  file(MAKE_DIRECTORY ${_dir})
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/python/humanoid_nbv/${_file} ${_dev_package}/${_file}
       SYMBOLIC)
endforeach()
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${_dev_package})

install(TARGETS _core LIBRARY DESTINATION humanoid_nbv)
