# flexrom::rom: reductions (Craig–Bampton, GFEM-to-beam, load transfer). Built on flexrom::core.
# One responsibility per source file; new files in src/ are picked up by the glob.
file(GLOB flexrom_rom_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(flexrom_rom STATIC ${flexrom_rom_sources})
add_library(flexrom::rom ALIAS flexrom_rom)
target_include_directories(flexrom_rom PUBLIC include)
target_link_libraries(flexrom_rom PUBLIC flexrom::core PRIVATE ${BLAS_LIBRARIES})
target_compile_options(flexrom_rom PRIVATE ${flexrom_warnings})
target_compile_definitions(flexrom_rom PRIVATE EIGEN_USE_BLAS)
