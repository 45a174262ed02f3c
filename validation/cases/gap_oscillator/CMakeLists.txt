# One DOF between two symmetric gaps (METHODS.md §6-7): flexrom's SOL 129 deck run through the
# command line against the exact piecewise solution (contact instants, period, peak gap force
# within 0.1 %, constraint forces at the grounded gap ends).
find_program(FLEXROM_PYTHON3 python3 REQUIRED)
add_test(NAME gap_oscillator.exact_piecewise
         COMMAND ${FLEXROM_PYTHON3} "${CMAKE_CURRENT_SOURCE_DIR}/check_oscillator.py" $<TARGET_FILE:flexrom>
                 "${CMAKE_CURRENT_SOURCE_DIR}/oscillator.bdf")
