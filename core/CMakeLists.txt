add_library(flexrom_core
  src/bdf_deck.cpp
  src/bdf_fields.cpp
  src/bdf_reader.cpp
  src/coordinates.cpp
  src/beam_sections.cpp
  src/beam_element.cpp
  src/point_elements.cpp
  src/laminate.cpp
  src/shell_element.cpp
  src/solid_element.cpp
  src/element_quality.cpp
  src/bdf_reader_shells_solids.cpp
  src/assembly.cpp
  src/constraints.cpp
  src/factorization.cpp
  src/fill_ordering.cpp
  src/supernodal_solve.cpp
  src/supernodal_numeric.cpp
  src/subtree_schedule.cpp
  src/first_touch.cpp
  src/block_krylov.cpp
  src/modal_solver.cpp
  src/static_solver.cpp
  src/mass_properties.cpp
  src/analysis.cpp
  src/hdf5_io.cpp
)
add_library(flexrom::core ALIAS flexrom_core)
target_include_directories(flexrom_core PUBLIC include)
target_include_directories(flexrom_core SYSTEM PUBLIC ${SPECTRA_INCLUDE_DIR} ${CHOLMOD_INCLUDE_DIR} ${HDF5_INCLUDE_DIRS})
target_link_libraries(flexrom_core PUBLIC Eigen3::Eigen fmt::fmt ${HDF5_C_LIBRARIES}
  PRIVATE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY} ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})
target_compile_options(flexrom_core PRIVATE ${flexrom_warnings})
# Eigen hands its large dense products to OpenBLAS (the Krylov basis updates)
target_compile_definitions(flexrom_core PRIVATE EIGEN_USE_BLAS)
