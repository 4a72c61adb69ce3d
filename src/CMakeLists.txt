# version_info.hpp: regenerated at every build (the commit may have changed), rewritten only when it differs.
set(DCFLOW_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/common/version_info.hpp)
add_custom_target(dcflow_version_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DGIT=${GIT_EXECUTABLE}
          -DIN=${CMAKE_CURRENT_SOURCE_DIR}/common/version_info.hpp.in -DOUT=${DCFLOW_VERSION_HEADER}
          -DDCFLOW_VERSION=${PROJECT_VERSION} -DDCFLOW_BUILD_TYPE=${CMAKE_BUILD_TYPE}
          "-DDCFLOW_COMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          -P ${PROJECT_SOURCE_DIR}/cmake/version_info.cmake
  BYPRODUCTS ${DCFLOW_VERSION_HEADER}
  COMMENT "dcflow version info"
  VERBATIM)

add_library(dcflow_core STATIC
  common/version.cpp
  common/options.cpp
  common/checkpoint.cpp
  common/finite.cpp
  common/columns.cpp
  common/scene.cpp
  common/effects.cpp
  common/log.cpp
  common/output.cpp
  common/driver.cpp
  common/methods.cpp
  les/grid.cpp
  les/ppe_multigrid.cpp
  les/plic.cpp
  les/vof.cpp
  les/momentum.cpp
  les/projection.cpp
  les/viscous_implicit.cpp
  les/sgs.cpp
  les/scalar.cpp
  les/phase_field.cpp
  les/interface.cpp
  les/diffusion.cpp
  les/viscosity.cpp
  les/gravity.cpp
  les/surface_tension.cpp
  les/register.cpp
  les/les_method.cpp
  sph/sph_method.cpp
  sph/kernel.cpp
  sph/neighbours.cpp
  sph/halo.cpp
  sph/particles.cpp
  sph/ppe.cpp
  sph/gravity.cpp
  sph/viscosity.cpp
  sph/surface_tension.cpp
  sph/diffusion.cpp
  sph/register.cpp
  sph/search.cpp
  sph/continuity.cpp
  sph/kernel_correction.cpp
  sph/pressure.cpp
  sph/correct.cpp
  sph/shifting.cpp
  sph/walls.cpp
)
target_include_directories(dcflow_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(dcflow_core dcflow_version_info)
target_link_libraries(dcflow_core PUBLIC PkgConfig::PETSc PkgConfig::HDF5 MPI::MPI_CXX Eigen3::Eigen
                      PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(dcflow_core PUBLIC DCFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(dcflow main.cpp)
target_link_libraries(dcflow PRIVATE dcflow_core)
set_target_properties(dcflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
