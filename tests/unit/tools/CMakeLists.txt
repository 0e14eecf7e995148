# Tests of the host tools, one folder per tools/<tool>.
arcsym_add_subdirs(${CMAKE_CURRENT_SOURCE_DIR})
