# Verification cases: each folder compares flexrom with a reference nobody here wrote.
add_subdirectory(nastran_beams)
add_subdirectory(cli)
add_subdirectory(craig_bampton)
add_subdirectory(load_transfer)
add_subdirectory(calculix)
add_subdirectory(beam_aircraft)
add_subdirectory(regional_gfem)
add_subdirectory(gap_oscillator)
