# Each stage directory holds its own CMakeLists.txt calling hnbv_add_stage(); a stage that is
# not there yet is skipped, so the pipeline grows one stage at a time.
foreach(stage IN LISTS HNBV_STAGES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/humanoid_nbv/${stage}/CMakeLists.txt)
    add_subdirectory(humanoid_nbv/${stage})
  endif()
endforeach()
