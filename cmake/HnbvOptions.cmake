# Warnings and sanitizers shared by every target of the project.
add_library(hnbv_options INTERFACE)
add_library(hnbv::options ALIAS hnbv_options)
target_compile_options(hnbv_options INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
target_include_directories(hnbv_options INTERFACE ${PROJECT_SOURCE_DIR}/cpp)

if(HNBV_SANITIZE)
  set(_san -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_compile_options(hnbv_options INTERFACE ${_san})
  target_link_options(hnbv_options INTERFACE ${_san})
endif()
