# Load transfer end to end through the CLI (METHODS.md §5): synthetic flap loads → flexrom transfer
# → conservation re-checked from the output files by an independent script (sums in long double /
# math.fsum), plus the one-step CSV form, the Fluent step-file form and the exit status of bad input.
set(flexrom_venv_python "${CMAKE_SOURCE_DIR}/.venv/bin/python")
add_test(NAME load_transfer.cli_end_to_end
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh" $<TARGET_FILE:flexrom> "${CMAKE_CURRENT_SOURCE_DIR}"
                 "${flexrom_venv_python}")
set_tests_properties(load_transfer.cli_end_to_end PROPERTIES TIMEOUT 120)
