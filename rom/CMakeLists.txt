# flexrom::rom: reductions (Craig–Bampton, GFEM-to-beam, load transfer). Built on flexrom::core.
add_library(flexrom_rom INTERFACE)
add_library(flexrom::rom ALIAS flexrom_rom)
target_include_directories(flexrom_rom INTERFACE include)
target_link_libraries(flexrom_rom INTERFACE flexrom::core)
