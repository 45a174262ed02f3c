# Command-line behaviour: exit codes, messages, JSON keys, HDF5 schema.
add_test(NAME cli.behaviour
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli_checks.sh" $<TARGET_FILE:flexrom>
                 "${CMAKE_SOURCE_DIR}/data/models/wing_stick.bdf" "${CMAKE_CURRENT_SOURCE_DIR}")
