# CalculiX (ccx) as an independent solver: the same generated models (tools/models/wingbox.py) in
# flexrom and in ccx, first ten frequencies within 1 % (compare_calculix.py says which elements).
# A missing ccx is a failure, not a skip (tools/setup.sh installs it).
find_program(FLEXROM_PYTHON3 python3 REQUIRED)
foreach(case wingbox block)
  add_test(NAME calculix.${case}
           COMMAND ${FLEXROM_PYTHON3} "${CMAKE_CURRENT_SOURCE_DIR}/compare_calculix.py" --case ${case}
                   --flexrom $<TARGET_FILE:flexrom> --generator "${CMAKE_SOURCE_DIR}/tools/models/wingbox.py"
                   --modes 10 --tol 0.01)
  # ccx runs on two threads: keep ctest -j2 from running another test beside it.
  set_tests_properties(calculix.${case} PROPERTIES TIMEOUT 300 PROCESSORS 2)
endforeach()
