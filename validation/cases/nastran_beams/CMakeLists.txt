# 44 MSC Nastran CBAR/CBEAM cantilevers (SOL 103 + SOL 101), read in place from ../shared.
set(ref "${FLEXROM_SHARED_DIR}/reference-cases/nastran_beams")
if(NOT EXISTS "${ref}/nastran_ref_results")
  message(FATAL_ERROR "Nastran reference cases not found at ${ref}: shared/ must lie beside the clone "
                      "(or set FLEXROM_SHARED_DIR)")
endif()
file(GLOB case_dirs LIST_DIRECTORIES true "${ref}/nastran_ref_results/*")
set(count 0)
foreach(dir ${case_dirs})
  if(IS_DIRECTORY "${dir}")
    get_filename_component(name "${dir}" NAME)
    add_test(NAME nastran_beams.${name}
             COMMAND flexrom_verify_nastran ${name} "${ref}/nastran_input_files" "${ref}/nastran_ref_results"
                     --freq-tol 1e-3 --mac-min 0.999 --disp-tol 1e-3)
    math(EXPR count "${count} + 1")
  endif()
endforeach()
if(NOT count EQUAL 44)
  message(FATAL_ERROR "expected 44 Nastran beam cases in ${ref}, found ${count}")
endif()
