# Craig–Bampton verification (METHODS.md §2, [CB] §4): the synthetic high-lift components of
# data/models/high_lift (tools/models/high_lift_components.py) against their full models, the
# station spring forces through a component assembly, and a split-and-reassembled beam; then the
# command line end to end (reduce cb, modes on the reduced model, DMIG read back).
add_test(NAME craig_bampton.static_validation
         COMMAND $<TARGET_FILE:flexrom_verify_craig_bampton> "${CMAKE_SOURCE_DIR}/data/models/high_lift")
add_test(NAME craig_bampton.cli
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli_checks.sh" $<TARGET_FILE:flexrom>
                 "${CMAKE_SOURCE_DIR}/data/models/high_lift" "${CMAKE_SOURCE_DIR}/.venv/bin/python")
