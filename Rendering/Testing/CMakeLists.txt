# Regression-image tests of vtkIsoRayCastMapper against baselines in Rendering/Testing/Baseline;
# they render through OpenGL, so ctest runs under xvfb-run (scripts/test.sh).
add_executable(TestIsoRayCastMapper TestIsoRayCastMapper.cxx TestIsoRayCastMapperReferences.cxx)
target_link_libraries(TestIsoRayCastMapper PRIVATE IsoKD::Rendering IsoKD::Filters VTK::IOXML VTK::IOImage VTK::FiltersCore VTK::FiltersSources
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::TestingRendering VTK::InteractionStyle)
target_compile_definitions(TestIsoRayCastMapper PRIVATE ISOKD_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/Data")
vtk_module_autoinit(TARGETS TestIsoRayCastMapper MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2
  VTK::InteractionStyle)
# vtkIsoPicker (GoogleTest; each test renders offscreen).
include(GoogleTest)
add_executable(TestIsoPicker TestIsoPicker.cxx)
target_link_libraries(TestIsoPicker PRIVATE IsoKD::Rendering IsoKD::Filters VTK::IOXML VTK::FiltersSources
  VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2 VTK::TestingRendering GTest::gtest_main)
target_compile_definitions(TestIsoPicker PRIVATE ISOKD_PROJECT_DATA_DIR="${PROJECT_SOURCE_DIR}/Data")
vtk_module_autoinit(TARGETS TestIsoPicker MODULES VTK::RenderingOpenGL2 VTK::RenderingVolumeOpenGL2)
gtest_discover_tests(TestIsoPicker DISCOVERY_TIMEOUT 60 PROPERTIES LABELS Rendering)

foreach(scene exact neubauer linear midpoint two_surfaces geometry_depth clipping_plane parallel_projection
    transformed_volume nonunit_spacing image_sample_distance attached_tree viewports
    two_volumes_depth cropping_cross scene_lights shadows_ao)
  add_test(NAME render.${scene}
    COMMAND TestIsoRayCastMapper ${scene} ${ISOKD_SHARED_DATA_DIR}
      -V ${CMAKE_CURRENT_SOURCE_DIR}/Baseline/${scene}.png -T ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(render.${scene} PROPERTIES LABELS Rendering SKIP_RETURN_CODE 77)
endforeach()
add_test(NAME render.methods_distinct COMMAND TestIsoRayCastMapper methods_distinct ${ISOKD_SHARED_DATA_DIR}
  ${CMAKE_CURRENT_SOURCE_DIR}/Baseline)
set_tests_properties(render.methods_distinct PROPERTIES LABELS Rendering SKIP_RETURN_CODE 77)
add_test(NAME render.frames_in_a_row COMMAND TestIsoRayCastMapper frames_in_a_row ${ISOKD_SHARED_DATA_DIR}
  ${PROJECT_SOURCE_DIR}/Data)
set_tests_properties(render.frames_in_a_row PROPERTIES LABELS Rendering)
add_test(NAME render.alone_in_renderer COMMAND TestIsoRayCastMapper alone_in_renderer ${ISOKD_SHARED_DATA_DIR})
set_tests_properties(render.alone_in_renderer PROPERTIES LABELS Rendering)
add_test(NAME render.tie_rule_coverage COMMAND TestIsoRayCastMapper tie_rule_coverage ${ISOKD_SHARED_DATA_DIR})
set_tests_properties(render.tie_rule_coverage PROPERTIES LABELS Rendering)
add_test(NAME render.bad_input COMMAND TestIsoRayCastMapper bad_input ${ISOKD_SHARED_DATA_DIR})
set_tests_properties(render.bad_input PROPERTIES LABELS Rendering SKIP_RETURN_CODE 77)
add_test(NAME render.same_as_core COMMAND TestIsoRayCastMapper same_as_core ${ISOKD_SHARED_DATA_DIR}
  ${PROJECT_SOURCE_DIR}/Data)
set_tests_properties(render.same_as_core PROPERTIES LABELS Rendering SKIP_RETURN_CODE 77)
add_test(NAME render.stale_attached_tree COMMAND TestIsoRayCastMapper stale_attached_tree ${ISOKD_SHARED_DATA_DIR}
  ${PROJECT_SOURCE_DIR}/Data)
set_tests_properties(render.stale_attached_tree PROPERTIES LABELS Rendering SKIP_RETURN_CODE 77)
add_test(NAME render.gpu_side_by_side COMMAND TestIsoRayCastMapper gpu_side_by_side ${ISOKD_SHARED_DATA_DIR})
set_tests_properties(render.gpu_side_by_side PROPERTIES LABELS Rendering SKIP_RETURN_CODE 77)
add_test(NAME render.translucent_gpu COMMAND TestIsoRayCastMapper translucent_gpu ${ISOKD_SHARED_DATA_DIR})
set_tests_properties(render.translucent_gpu PROPERTIES LABELS Rendering)
add_test(NAME render.direction_matrix COMMAND TestIsoRayCastMapper direction_matrix ${ISOKD_SHARED_DATA_DIR})
set_tests_properties(render.direction_matrix PROPERTIES LABELS Rendering SKIP_RETURN_CODE 77)

# The same pipeline in C++ (Examples/RenderIsosurface.cxx), against the Python pipeline's baseline:
# in the OSMesa build (scripts/osmesa.sh) this is the one that runs with no display at all.
add_test(NAME render.cxx_pipeline
  COMMAND isokd-vtk-render ${PROJECT_SOURCE_DIR}/Data/marschner_lobb.vti 0.5 ${CMAKE_CURRENT_BINARY_DIR}/cxx_pipeline.png
    -V ${CMAKE_CURRENT_SOURCE_DIR}/Baseline/python_pipeline.png -T ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(render.cxx_pipeline PROPERTIES LABELS Rendering)

# The installed package (cmake --install into the build folder) used by a project of its own:
# Examples/ configured with find_package(IsoKD) against that install, built, and its program
# run against the same baseline.
# The prefix is emptied first: headers an older build installed must not stand in for missing ones.
add_test(NAME install.clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${ISOKD_TEST_INSTALL_PREFIX})
set_tests_properties(install.clean PROPERTIES FIXTURES_SETUP installed LABELS Rendering)
add_test(NAME install.tree COMMAND ${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${ISOKD_TEST_INSTALL_PREFIX})
set_tests_properties(install.tree PROPERTIES FIXTURES_SETUP installed DEPENDS install.clean LABELS Rendering)
set(downstream "${CMAKE_CURRENT_BINARY_DIR}/downstream")
add_test(NAME install.downstream_cxx
  COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${PROJECT_SOURCE_DIR}/Examples ${downstream}
    --build-generator ${CMAKE_GENERATOR} --build-makeprogram ${CMAKE_MAKE_PROGRAM}
    --build-options -DCMAKE_PREFIX_PATH=${ISOKD_TEST_INSTALL_PREFIX} -DCMAKE_BUILD_TYPE=Release
      -DVTK_DIR=${VTK_DIR} -DParaView_DIR=${ParaView_DIR}
    --test-command ${downstream}/isokd-vtk-render ${PROJECT_SOURCE_DIR}/Data/marschner_lobb.vti 0.5
      ${CMAKE_CURRENT_BINARY_DIR}/downstream_pipeline.png
      -V ${CMAKE_CURRENT_SOURCE_DIR}/Baseline/python_pipeline.png -T ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(install.downstream_cxx PROPERTIES FIXTURES_REQUIRED installed LABELS Rendering)
# Its Core-only program (Examples/CorePick.cxx), built there with each installed Core header alone.
add_test(NAME install.downstream_core COMMAND ${downstream}/isokd-core-pick)
set_tests_properties(install.downstream_core PROPERTIES DEPENDS install.downstream_cxx FIXTURES_REQUIRED installed
  LABELS Rendering)

# BUILD_TESTING=OFF needs none of the test tools.
add_test(NAME cmake.build_testing_off COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}
  -DBINARY=${CMAKE_BINARY_DIR}/Testing/no-tests -DGENERATOR=${CMAKE_GENERATOR}
  "-DOPTIONS=-DISOKD_USE_PARAVIEW=${ISOKD_USE_PARAVIEW}\;-DVTK_DIR=${VTK_DIR}"
  -P ${PROJECT_SOURCE_DIR}/cmake/CheckConfigureWithoutTests.cmake)
set_tests_properties(cmake.build_testing_off PROPERTIES LABELS Rendering)

if(NOT ISOKD_HAVE_PARAVIEW)
  return() # the Python tests need pvpython and the wrapped package
endif()
# The README's Python pipeline, compared with its baseline through vtkTesting.
add_test(NAME python.render_pipeline
  COMMAND ${ISOKD_PVPYTHON} ${PROJECT_SOURCE_DIR}/Examples/render_isosurface.py ${ISOKD_PYTHON_BUILD_DIR}
    ${PROJECT_SOURCE_DIR}/Data/marschner_lobb.vti 0.5 ${CMAKE_CURRENT_BINARY_DIR}/python_pipeline.png
    -V ${CMAKE_CURRENT_SOURCE_DIR}/Baseline/python_pipeline.png -T ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python.render_pipeline PROPERTIES LABELS Rendering)

# Picking with the mouse (Examples/pick_isosurface.py): one click driven through the interactor
# must put the marker on the sphere's surface.
add_test(NAME python.pick_example
  COMMAND ${ISOKD_PVPYTHON} ${PROJECT_SOURCE_DIR}/Examples/pick_isosurface.py ${ISOKD_PYTHON_BUILD_DIR}
    ${PROJECT_SOURCE_DIR}/Data/sphere.vti 0 --test)
set_tests_properties(python.pick_example PROPERTIES LABELS Rendering)

# The same pipeline under pvbatch.
find_program(ISOKD_PVBATCH pvbatch REQUIRED)
add_test(NAME python.render_pipeline_pvbatch
  COMMAND ${ISOKD_PVBATCH} ${PROJECT_SOURCE_DIR}/Examples/render_isosurface.py ${ISOKD_PYTHON_BUILD_DIR}
    ${PROJECT_SOURCE_DIR}/Data/marschner_lobb.vti 0.5 ${CMAKE_CURRENT_BINARY_DIR}/pvbatch_pipeline.png
    -V ${CMAKE_CURRENT_SOURCE_DIR}/Baseline/python_pipeline.png -T ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python.render_pipeline_pvbatch PROPERTIES LABELS Rendering)

# The same pipeline from the installed tree (install.tree).
add_test(NAME python.render_pipeline_installed
  COMMAND ${ISOKD_PVPYTHON} ${PROJECT_SOURCE_DIR}/Examples/render_isosurface.py ${ISOKD_TEST_INSTALL_PREFIX}/${PARAVIEW_PYTHONPATH}
    ${PROJECT_SOURCE_DIR}/Data/marschner_lobb.vti 0.5 ${CMAKE_CURRENT_BINARY_DIR}/installed_pipeline.png
    -V ${CMAKE_CURRENT_SOURCE_DIR}/Baseline/python_pipeline.png -T ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python.render_pipeline_installed PROPERTIES FIXTURES_REQUIRED installed LABELS Rendering)
