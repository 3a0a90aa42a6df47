# Tests of IsoKD::Filters: C++ (GoogleTest, vtkNew pipelines) and Python (pvpython).
include(GoogleTest)
add_executable(IsoKDFiltersTests TestIsoKdTreeFilter.cxx)
target_link_libraries(IsoKDFiltersTests PRIVATE IsoKD::Filters IsoKD::VtkCore VTK::IOXML VTK::ImagingCore VTK::FiltersCore
  VTK::FiltersSources GTest::gtest_main)
target_compile_definitions(IsoKDFiltersTests PRIVATE ISOKD_DATA_DIR="${PROJECT_SOURCE_DIR}/Data")
gtest_discover_tests(IsoKDFiltersTests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS Filters)

if(NOT ISOKD_HAVE_PARAVIEW)
  return() # the Python tests need pvpython and the wrapped package
endif()
find_program(ISOKD_PVPYTHON pvpython REQUIRED)
add_test(NAME python.KdTreeFilter
  COMMAND ${ISOKD_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_kdtree_filter.py
  ${ISOKD_PYTHON_BUILD_DIR} ${PROJECT_SOURCE_DIR}/Data/marschner_lobb.vti ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python.KdTreeFilter PROPERTIES LABELS Filters)
