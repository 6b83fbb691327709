# The bottom floor: text and number formatting for messages and reports, the CSV tokenizer and
# CsvTable (every reader's line loop and every experiment's output table). It depends on the
# standard library only, so that every other folder can use it.
file(GLOB_RECURSE MAST_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
mast_add_library(mast_common common ${MAST_COMMON_SOURCES})
