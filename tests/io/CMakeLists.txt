# Snapshots, progress, checkpoints and resume (issue 9): shell drivers run by
# `slurry` and judged by python3 helpers (xml.etree, base64, json).
set(IO ${CMAKE_CURRENT_SOURCE_DIR})
foreach(t resume resume_anisotropy resume_jeffery threads vtu vti progress interrupt_pcall)
  add_test(NAME io_${t}
    COMMAND bash ${IO}/test_${t}.sh $<TARGET_FILE:slurry> ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${t}
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(io_${t} PROPERTIES LABELS ci)
endforeach()
