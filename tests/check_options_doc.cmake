# options_doc: docs/options.md must be what `slurry --options-doc` prints from
# the option declarations the validation uses (lua/options.cpp), so the
# reference cannot drift from the code.
execute_process(COMMAND ${SLURRY} --options-doc RESULT_VARIABLE rc OUTPUT_VARIABLE generated)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "slurry --options-doc failed (exit code ${rc})")
endif()
file(READ ${DOC} committed)
if(NOT generated STREQUAL committed)
  file(WRITE ${OUT} "${generated}")
  message(FATAL_ERROR "docs/options.md differs from the option declarations in lua/options.cpp "
                      "(generated: ${OUT}; diff -u docs/options.md ${OUT}). "
                      "Run: build/slurry --options-doc > docs/options.md")
endif()
message("docs/options.md matches the declarations")
