# isokd.pyvista in the PyVista venv that scripts/test.sh makes (build/pyvista-venv, README
# "PyVista"), off-screen under the tests' X server; the example too. Without the venv the tests
# print why and are skipped (they fail when the CI variable is set).
set(pyvista_python "${CMAKE_BINARY_DIR}/pyvista-venv/bin/python")
add_test(NAME python.pyvista COMMAND ${CMAKE_COMMAND} -E env "ISOKD_PYTHON_PACKAGE=${ISOKD_PYTHON_BUILD_DIR}"
  "ISOKD_PYVISTA_PYTHON=${pyvista_python}" ${CMAKE_CURRENT_SOURCE_DIR}/run_with_pyvista.sh
  ${CMAKE_CURRENT_SOURCE_DIR}/test_pyvista.py)
add_test(NAME python.pyvista_example COMMAND ${CMAKE_COMMAND} -E env "ISOKD_PYVISTA_PYTHON=${pyvista_python}"
  ${CMAKE_CURRENT_SOURCE_DIR}/run_with_pyvista.sh ${PROJECT_SOURCE_DIR}/Examples/pyvista_isosurface.py
  ${ISOKD_PYTHON_BUILD_DIR} ${ISOKD_SHARED_DATA_DIR}/headsq.vti ${CMAKE_CURRENT_BINARY_DIR}/pyvista_example.png
  --check)
set_tests_properties(python.pyvista python.pyvista_example PROPERTIES LABELS Python SKIP_RETURN_CODE 77 TIMEOUT 300)
