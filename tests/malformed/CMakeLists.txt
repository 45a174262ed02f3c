# Malformed-input catalogue (README.md): each group's cases through the real flexrom executable,
# one ctest test per group (the whole catalogue runs in a few seconds). python3 is Debian's
# (the runner needs nothing beyond the standard library).
find_program(FLEXROM_PYTHON3 python3 REQUIRED)
foreach(group bdf toml csv fluent hdf5 reduced transient)
  add_test(NAME malformed.${group}
           COMMAND ${FLEXROM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_catalogue.py $<TARGET_FILE:flexrom> ${group})
endforeach()
# No output that looks complete after a failure: runs killed mid-way (SIGKILL, SIGTERM) and
# failing runs of every writer leave neither OUT nor a file that could pass for it.
add_test(NAME malformed.atomic_outputs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/atomic_outputs.sh $<TARGET_FILE:flexrom> ${CMAKE_CURRENT_SOURCE_DIR})
