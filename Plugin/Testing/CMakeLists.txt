# The ParaView plugin from Python: pvpython, pvbatch and client-server (pvserver on a free
# local port), each rendering engine.vti with "IsoKD Ray Cast" and compared with one baseline.
set(plugin "$<TARGET_FILE:IsoKD>")
set(engine "${ISOKD_SHARED_DATA_DIR}/engine.vti")
set(baseline -V "${CMAKE_CURRENT_SOURCE_DIR}/Baseline/plugin_engine.png" -T "${CMAKE_CURRENT_BINARY_DIR}")
add_test(NAME plugin.pvpython COMMAND ${ISOKD_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_plugin.py
  ${plugin} ${engine} ${CMAKE_CURRENT_BINARY_DIR}/pvpython.png ${baseline})
add_test(NAME plugin.pvbatch COMMAND ${ISOKD_PVBATCH} ${CMAKE_CURRENT_SOURCE_DIR}/test_plugin.py
  ${plugin} ${engine} ${CMAKE_CURRENT_BINARY_DIR}/pvbatch.png ${baseline})
add_test(NAME plugin.client_server COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/client_server.sh
  ${CMAKE_CURRENT_SOURCE_DIR}/test_plugin.py ${plugin} ${engine} ${CMAKE_CURRENT_BINARY_DIR}/client_server.png ${baseline})
# Two MPI ranks, each holding and ray-casting a piece of the volume, composited by IceT.
find_program(ISOKD_MPIEXEC NAMES mpiexec mpirun REQUIRED)
add_test(NAME plugin.mpi_two_ranks COMMAND ${ISOKD_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
  ${ISOKD_PVBATCH} --mpi ${CMAKE_CURRENT_SOURCE_DIR}/test_plugin.py
  ${plugin} ${engine} ${CMAKE_CURRENT_BINARY_DIR}/mpi.png ${baseline})
set_tests_properties(plugin.pvpython plugin.pvbatch plugin.client_server plugin.mpi_two_ranks PROPERTIES
  LABELS Plugin TIMEOUT 120)
# Shadows and ambient occlusion through the representation's properties (pvbatch, in-process).
add_test(NAME plugin.shadows COMMAND ${ISOKD_PVBATCH} ${CMAKE_CURRENT_SOURCE_DIR}/test_shadows.py ${plugin}
  ${CMAKE_CURRENT_BINARY_DIR}/shadows ${engine} -V ${CMAKE_CURRENT_SOURCE_DIR}/Baseline/plugin_shadows_engine.png
  -T ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(plugin.shadows PROPERTIES LABELS Plugin TIMEOUT 120)
# Cell and point selection, hover and ConvertDisplayToPointOnSurface over an IsoKD surface,
# against vtkIsoPicker's exact picks.
add_test(NAME plugin.surface_picking COMMAND ${ISOKD_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_surface_picking.py
  ${plugin} ${ISOKD_PYTHON_BUILD_DIR} ${PROJECT_SOURCE_DIR}/Data/sphere.vti)
set_tests_properties(plugin.surface_picking PROPERTIES LABELS Plugin TIMEOUT 300)
# The points ConvertDisplayToPointOnSurface finds on 1 and 2 ranks and client-server are the same.
set(picking_ranks ${CMAKE_CURRENT_SOURCE_DIR}/test_surface_picking_ranks.py)
set(sphere ${PROJECT_SOURCE_DIR}/Data/sphere.vti)
add_test(NAME plugin.surface_picking_one_rank COMMAND ${ISOKD_PVBATCH} ${picking_ranks} record ${plugin} ${sphere}
  ${CMAKE_CURRENT_BINARY_DIR}/surface_picking_one_rank.json)
add_test(NAME plugin.surface_picking_two_ranks COMMAND ${ISOKD_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
  ${ISOKD_PVBATCH} --mpi ${picking_ranks} record ${plugin} ${sphere} ${CMAKE_CURRENT_BINARY_DIR}/surface_picking_two_ranks.json)
add_test(NAME plugin.surface_picking_ranks_agree COMMAND ${ISOKD_PVPYTHON} ${picking_ranks} compare
  ${CMAKE_CURRENT_BINARY_DIR}/surface_picking_one_rank.json ${CMAKE_CURRENT_BINARY_DIR}/surface_picking_two_ranks.json)
add_test(NAME plugin.surface_picking_client_server COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/client_server.sh
  ${picking_ranks} record ${plugin} ${sphere} ${CMAKE_CURRENT_BINARY_DIR}/surface_picking_client_server.json)
add_test(NAME plugin.surface_picking_client_server_agrees COMMAND ${ISOKD_PVPYTHON} ${picking_ranks} compare
  ${CMAKE_CURRENT_BINARY_DIR}/surface_picking_one_rank.json
  ${CMAKE_CURRENT_BINARY_DIR}/surface_picking_client_server.json)
set_tests_properties(plugin.surface_picking_one_rank plugin.surface_picking_two_ranks
  plugin.surface_picking_client_server PROPERTIES
  FIXTURES_SETUP surface_picking_ranks LABELS Plugin TIMEOUT 200)
set_tests_properties(plugin.surface_picking_ranks_agree plugin.surface_picking_client_server_agrees PROPERTIES
  FIXTURES_REQUIRED surface_picking_ranks LABELS Plugin)
# Translucent surfaces (ParaView's default look): 1 and 2 ranks agree to rounding.
set(ranks_script ${CMAKE_CURRENT_SOURCE_DIR}/test_translucent_ranks.py)
add_test(NAME plugin.translucent_one_rank COMMAND ${ISOKD_PVBATCH} ${ranks_script} render ${plugin} ${engine}
  ${CMAKE_CURRENT_BINARY_DIR}/translucent_one_rank.png)
add_test(NAME plugin.translucent_two_ranks COMMAND ${ISOKD_MPIEXEC} --allow-run-as-root --oversubscribe -np 2
  ${ISOKD_PVBATCH} --mpi ${ranks_script} render ${plugin} ${engine} ${CMAKE_CURRENT_BINARY_DIR}/translucent_two_ranks.png)
add_test(NAME plugin.translucent_ranks_agree COMMAND ${ISOKD_PVPYTHON} ${ranks_script} compare
  ${CMAKE_CURRENT_BINARY_DIR}/translucent_one_rank.png ${CMAKE_CURRENT_BINARY_DIR}/translucent_two_ranks.png)
set_tests_properties(plugin.translucent_one_rank plugin.translucent_two_ranks PROPERTIES
  FIXTURES_SETUP translucent_ranks LABELS Plugin TIMEOUT 120)
set_tests_properties(plugin.translucent_ranks_agree PROPERTIES FIXTURES_REQUIRED translucent_ranks LABELS Plugin)

# The ParaView GUI itself, under the X server of xvfb-run.
find_program(ISOKD_PARAVIEW paraview REQUIRED)
add_test(NAME plugin.gui COMMAND ${CMAKE_COMMAND} -DPARAVIEW=${ISOKD_PARAVIEW}
  -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/test_plugin.py
  "-DARGS=${plugin} ${engine} ${CMAKE_CURRENT_BINARY_DIR}/gui.png -V ${CMAKE_CURRENT_SOURCE_DIR}/Baseline/plugin_engine.png -T ${CMAKE_CURRENT_BINARY_DIR}"
  -DRESULT=${CMAKE_CURRENT_BINARY_DIR}/gui_result.txt -P ${CMAKE_CURRENT_SOURCE_DIR}/RunGui.cmake)
set_tests_properties(plugin.gui PROPERTIES LABELS Plugin TIMEOUT 150)

# Switching a freshly opened image to "IsoKD Ray Cast" and nothing else shows a shaded surface,
# in pvpython and in the GUI (whose whole window is dumped with xwd and checked).
add_test(NAME plugin.switch_representation COMMAND ${ISOKD_PVPYTHON}
  ${CMAKE_CURRENT_SOURCE_DIR}/test_switch_representation.py ${plugin} ${engine}
  ${CMAKE_CURRENT_BINARY_DIR}/switch_representation.png)
add_test(NAME plugin.gui_switch_representation COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gui_screenshot.sh
  ${ISOKD_PARAVIEW} ${ISOKD_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_switch_representation.py
  ${CMAKE_CURRENT_BINARY_DIR}/gui_switch_representation.png ${plugin} ${engine})
set_tests_properties(plugin.switch_representation plugin.gui_switch_representation PROPERTIES
  LABELS Plugin TIMEOUT 150)

# Found through PV_PLUGIN_PATH without LoadPlugin (the folder holding IsoKD.so).
add_test(NAME plugin.pv_plugin_path COMMAND ${CMAKE_COMMAND} -E env "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:IsoKD>"
  ${ISOKD_PVPYTHON} -c "import paraview.simple as s; s.IsoKDkDTree; print('IsoKD kD-Tree available')")
set_tests_properties(plugin.pv_plugin_path PROPERTIES LABELS Plugin PASS_REGULAR_EXPRESSION "IsoKD kD-Tree available")

# Installed: `cmake --install` puts IsoKD.so and isokd.plugins.xml (auto_load) into
# <prefix>/<libdir>/paraview-5.11/plugins, ParaView's own plugin folder for the default prefix.
# With PV_PLUGIN_CONFIG_FILE naming that xml, pvbatch and the GUI load IsoKD at start-up (listed
# in Tools > Manage Plugins) and render the baseline without any LoadPlugin.
set(installed_plugins "${ISOKD_TEST_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}")
add_test(NAME plugin.installed_pvbatch COMMAND ${CMAKE_COMMAND} -E env
  "PV_PLUGIN_CONFIG_FILE=${installed_plugins}/isokd.plugins.xml" ${ISOKD_PVBATCH}
  ${CMAKE_CURRENT_SOURCE_DIR}/test_plugin.py installed:${ISOKD_TEST_INSTALL_PREFIX} ${engine}
  ${CMAKE_CURRENT_BINARY_DIR}/installed_pvbatch.png ${baseline})
add_test(NAME plugin.installed_gui COMMAND ${CMAKE_COMMAND} -E env
  "PV_PLUGIN_CONFIG_FILE=${installed_plugins}/isokd.plugins.xml"
  ${CMAKE_COMMAND} -DPARAVIEW=${ISOKD_PARAVIEW} -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/test_plugin.py
  "-DARGS=installed:${ISOKD_TEST_INSTALL_PREFIX} ${engine} ${CMAKE_CURRENT_BINARY_DIR}/installed_gui.png -V ${CMAKE_CURRENT_SOURCE_DIR}/Baseline/plugin_engine.png -T ${CMAKE_CURRENT_BINARY_DIR}"
  -DRESULT=${CMAKE_CURRENT_BINARY_DIR}/installed_gui_result.txt -P ${CMAKE_CURRENT_SOURCE_DIR}/RunGui.cmake)
set_tests_properties(plugin.installed_pvbatch plugin.installed_gui PROPERTIES
  FIXTURES_REQUIRED installed LABELS Plugin TIMEOUT 150)

# Bad input in ParaView: cell-data-only images and an empty piece on one of two ranks draw
# nothing, report it, and neither crash nor hang.
add_test(NAME plugin.bad_input COMMAND ${CMAKE_COMMAND}
  "-DCOMMAND=${ISOKD_MPIEXEC};--allow-run-as-root;--oversubscribe;-np;2;${ISOKD_PVBATCH};--mpi;${CMAKE_CURRENT_SOURCE_DIR}/test_bad_input.py;${plugin}"
  "-DEXPECT=needs point scalars, the selected array is cell data;piece of the volume is empty;bad input handled"
  -P ${CMAKE_CURRENT_SOURCE_DIR}/RunExpect.cmake)
set_tests_properties(plugin.bad_input PROPERTIES LABELS Plugin TIMEOUT 150)

# IsoKD.xml against the classes it drives and Core's name tables (C++, no ParaView session).
include(GoogleTest)
add_executable(IsoKDPluginXmlTests TestPluginXml.cxx)
target_link_libraries(IsoKDPluginXmlTests PRIVATE IsoKD::Filters IsoKD::Rendering IsoKD::Core VTK::IOXMLParser
  GTest::gtest_main)
target_compile_definitions(IsoKDPluginXmlTests PRIVATE ISOKD_PLUGIN_XML="${PROJECT_SOURCE_DIR}/Plugin/IsoKD.xml")
gtest_discover_tests(IsoKDPluginXmlTests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS Plugin)
