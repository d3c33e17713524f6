# The Python package's tests (python/tests, pytest) as ctest tests, one per file, against this build's programs.
# Debian's interpreter first: python3-numpy, -pandas, -matplotlib and -pytest are installed for it (tools/bootstrap).
find_program(BIKESIM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT BIKESIM_PYTHON3)
  find_program(BIKESIM_PYTHON3 NAMES python3 REQUIRED)
endif()
foreach(file test_read test_plot test_ring)
  add_test(NAME python_${file}
           COMMAND ${BIKESIM_PYTHON3} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests/${file}.py)
  set_tests_properties(python_${file} PROPERTIES
    ENVIRONMENT "BIKESIM_BINARY_DIR=${PROJECT_BINARY_DIR};PYTHONPATH=${PROJECT_SOURCE_DIR}/python;MPLBACKEND=Agg;PYTHONDONTWRITEBYTECODE=1"
    LABELS python TIMEOUT 300)
endforeach()

# Every doctest case name reaches ctest whole: doctest_discover_tests splits a name at ';' (into entries that run
# nothing and pass).
add_test(NAME tests.case_names_discoverable
         COMMAND ${BIKESIM_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/support/case_names_discoverable.py ${PROJECT_SOURCE_DIR})
