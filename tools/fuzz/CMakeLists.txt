# Fuzz entry points (tools/fuzz/README.md). Built by any compiler: the replay driver feeds the
# kept inputs of tests/fuzz/<target>/ to them under ctest. With FLEXROM_FUZZ (clang,
# tools/fuzz.sh) each target also becomes a libFuzzer executable fuzz_<target>.
add_library(flexrom_fuzz_entries STATIC fuzz_support.cpp fuzz_bdf.cpp fuzz_surface_text.cpp fuzz_hdf5.cpp
                                        fuzz_toml.cpp)
target_link_libraries(flexrom_fuzz_entries PUBLIC flexrom_cli)
target_compile_options(flexrom_fuzz_entries PRIVATE ${flexrom_warnings})
target_compile_definitions(flexrom_fuzz_entries PRIVATE FLEXROM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(flexrom_fuzz_replay replay_main.cpp)
target_link_libraries(flexrom_fuzz_replay PRIVATE flexrom_fuzz_entries)
target_compile_options(flexrom_fuzz_replay PRIVATE ${flexrom_warnings})
add_executable(flexrom_fuzz_make_seeds make_seeds.cpp)
target_link_libraries(flexrom_fuzz_make_seeds PRIVATE flexrom::rom)
target_compile_options(flexrom_fuzz_make_seeds PRIVATE ${flexrom_warnings})
# toml++ guard (validation/apps/cli/toml_parser.h) checked with assertions on, as in the fuzz build
add_executable(flexrom_toml_guard_check toml_guard_check.cpp)
target_include_directories(flexrom_toml_guard_check PRIVATE ${CMAKE_SOURCE_DIR}/validation/apps)
target_compile_options(flexrom_toml_guard_check PRIVATE ${flexrom_warnings} -UNDEBUG)
add_test(NAME fuzz_regressions.toml_header_guard COMMAND flexrom_toml_guard_check)
set(flexrom_fuzz_targets bdf surface_csv surface_fluent surface_hdf5 toml reduced_model)
foreach(t ${flexrom_fuzz_targets})
  # the kept inputs: every crash, hang or report the fuzzer found (fixed), and the seeds
  add_test(NAME fuzz_regressions.${t}
           COMMAND flexrom_fuzz_replay ${t} ${CMAKE_SOURCE_DIR}/tests/fuzz/${t})
endforeach()

if(FLEXROM_FUZZ)
  # The readers under test (and the fuzz entries) are compiled here by clang with libFuzzer's
  # coverage, ASan and UBSan; the rest of flexrom (elements, assembly, solvers: what a deck that
  # reads is handed to) is linked from the gcc Release build in FLEXROM_FUZZ_BASE_BUILD
  # (build/), uninstrumented: on this shared 2-core machine an instrumented clang build of all
  # 74 sources takes well over an hour at nice 19. Crashes there are still caught (SIGSEGV,
  # aborts); memory errors inside the solvers are the job of the ASan build (build-sanitize/).
  set(FLEXROM_FUZZ_BASE_BUILD "${CMAKE_SOURCE_DIR}/build" CACHE PATH "gcc build whose libraries the fuzz targets link")
  file(GLOB fuzz_deck_sources ${CMAKE_SOURCE_DIR}/core/src/deck/*.cpp)
  set(fuzz_reader_sources
      ${fuzz_deck_sources}
      ${CMAKE_SOURCE_DIR}/core/src/io/hdf5_io.cpp
      ${CMAKE_SOURCE_DIR}/rom/src/surface_csv.cpp
      ${CMAKE_SOURCE_DIR}/rom/src/surface_fluent.cpp
      ${CMAKE_SOURCE_DIR}/rom/src/surface_series.cpp
      ${CMAKE_SOURCE_DIR}/rom/src/surface_hdf5.cpp
      ${CMAKE_SOURCE_DIR}/rom/src/reduced_model_io.cpp
      ${CMAKE_SOURCE_DIR}/validation/apps/cli/case_file.cpp
      ${CMAKE_SOURCE_DIR}/validation/apps/cli/common.cpp
      ${CMAKE_SOURCE_DIR}/validation/apps/cli/modes_command.cpp
      ${CMAKE_SOURCE_DIR}/validation/apps/cli/reduce_command.cpp
      ${CMAKE_SOURCE_DIR}/validation/apps/cli/transfer_command.cpp
      fuzz_support.cpp fuzz_bdf.cpp fuzz_surface_text.cpp fuzz_hdf5.cpp fuzz_toml.cpp)
  add_library(flexrom_fuzz_instrumented OBJECT ${fuzz_reader_sources})
  target_include_directories(flexrom_fuzz_instrumented PRIVATE
      ${CMAKE_SOURCE_DIR}/core/include ${CMAKE_SOURCE_DIR}/core/src ${CMAKE_SOURCE_DIR}/rom/include
      ${CMAKE_SOURCE_DIR}/validation/include ${CMAKE_SOURCE_DIR}/validation/apps)
  target_include_directories(flexrom_fuzz_instrumented SYSTEM PRIVATE ${SPECTRA_INCLUDE_DIR} ${CHOLMOD_INCLUDE_DIR}
                             ${HDF5_INCLUDE_DIRS})
  target_link_libraries(flexrom_fuzz_instrumented PRIVATE Eigen3::Eigen fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json)
  target_compile_definitions(flexrom_fuzz_instrumented PRIVATE FLEXROM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set(base ${FLEXROM_FUZZ_BASE_BUILD})
  foreach(t ${flexrom_fuzz_targets})
    add_executable(fuzz_${t} libfuzzer_main.cpp $<TARGET_OBJECTS:flexrom_fuzz_instrumented>)
    target_compile_definitions(fuzz_${t} PRIVATE FLEXROM_FUZZ_TARGET="${t}")
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${t} PRIVATE ${base}/validation/libflexrom_cli.a ${base}/rom/libflexrom_rom.a
                          ${base}/core/libflexrom_core.a fmt::fmt ${HDF5_C_LIBRARIES} ${CHOLMOD_LIBRARY}
                          ${SUITESPARSECONFIG_LIBRARY} ${LAPACK_LIBRARIES} ${BLAS_LIBRARIES})
  endforeach()
endif()
