add_library(dcflow_core STATIC
  common/options.cpp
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
)
target_include_directories(dcflow_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dcflow_core PUBLIC PkgConfig::PETSc PkgConfig::HDF5 MPI::MPI_CXX Eigen3::Eigen)
target_compile_definitions(dcflow_core PUBLIC DCFLOW_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(dcflow main.cpp)
target_link_libraries(dcflow PRIVATE dcflow_core)
set_target_properties(dcflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
