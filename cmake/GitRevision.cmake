# The build's git revision, refreshed on every build (not only at configure),
# so `slurry --version` and every summary.json name the code that produced them.
set(SLURRY_REVISION_FILE ${CMAKE_BINARY_DIR}/generated/slurry_revision.hpp)
add_custom_target(slurry_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${SLURRY_REVISION_FILE}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/WriteRevision.cmake
  BYPRODUCTS ${SLURRY_REVISION_FILE}
  COMMENT "slurry: recording git revision")
