# IsoKD: CPU iso-surface ray casting with exact cell intersection and min/max kD-trees.
# Core (no VTK) always builds. With ParaView 5.11 (which brings its VTK) found: the command-line
# tool, the VTK modules, their Python wrapping and the ParaView plugin. With
# -DISOKD_USE_PARAVIEW=OFF -DVTK_DIR=<a VTK >= 9.1> (e.g. one built for OSMesa, see
# scripts/osmesa.sh): the tool and the VTK modules with their C++ tests, no Python, no plugin.
cmake_minimum_required(VERSION 3.16)
project(IsoKD VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
option(BUILD_SHARED_LIBS "Build shared libraries (needed for the ParaView plugin)" ON)
option(ISOKD_ENABLE_VTK "Build the VTK-dependent parts when ParaView (or VTK) is found" ON)
option(ISOKD_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh)" OFF)
option(ISOKD_FUZZ "Build the libFuzzer targets in Fuzz/ (clang; scripts/sanitize.sh)" OFF)
option(ISOKD_USE_PARAVIEW "Build against ParaView (plugin, Python); OFF: a plain VTK from VTK_DIR" ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Installed IsoKD libraries find each other beside themselves and keep the paths of what they
# link outside the system folders (a VTK in its own prefix, e.g. the OSMesa build's), so
# programs built on the installed package run.
set(CMAKE_INSTALL_RPATH "$ORIGIN")
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

if(ISOKD_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(glm REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# The standard BUILD_TESTING option (CTest): OFF builds the libraries, the tool and the plugin
# without GoogleTest, pvpython, the ParaView GUI or mpiexec.
include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
endif()

set(ISOKD_HAVE_VTK OFF)
set(ISOKD_HAVE_PARAVIEW OFF)
if(ISOKD_ENABLE_VTK AND ISOKD_USE_PARAVIEW)
  find_package(ParaView 5.11 QUIET)
  if(ParaView_FOUND)
    set(ISOKD_HAVE_VTK ON)
    set(ISOKD_HAVE_PARAVIEW ON)
  else()
    message(STATUS "ParaView not found: building Core and its tests only")
  endif()
elseif(ISOKD_ENABLE_VTK)
  # The modules IsoKD's layers, tests and tool use (scripts/osmesa.sh builds exactly these).
  find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonExecutionModel FiltersCore
    FiltersSources ImagingCore IOXML IOImage RenderingCore RenderingVolume RenderingOpenGL2 RenderingVolumeOpenGL2
    InteractionStyle TestingRendering glew)
  set(ISOKD_HAVE_VTK ON)
  message(STATUS "Building against VTK ${VTK_VERSION} from ${VTK_DIR} (no ParaView: no plugin, no Python)")
endif()
if(ISOKD_HAVE_VTK)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json REQUIRED)
endif()
# ParaView finds a plugin by name in its own plugin folder (<its prefix>/<libdir>/paraview-5.11/
# plugins/<name>/), and pvpython imports from its own site-packages: unless told otherwise,
# install into ParaView's prefix (/usr for Debian's paraview), so `cmake --install build` puts
# IsoKD where ParaView and pvpython look.
if(ISOKD_HAVE_PARAVIEW AND CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX "${ParaView_PREFIX_PATH}" CACHE PATH "Install prefix (default: ParaView's)" FORCE)
endif()
include(GNUInstallDirs)

# Real volumes beside the project (../shared/data), used by tests and the benchmark.
get_filename_component(ISOKD_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" ABSOLUTE)
set(ISOKD_SHARED_DATA_DIR "${ISOKD_SHARED_DATA_DIR}" CACHE PATH "Folder holding engine.vti etc.")

add_subdirectory(Core)
if(ISOKD_FUZZ)
  add_subdirectory(Fuzz)
endif()
if(ISOKD_HAVE_VTK)
  # The VTK layers as VTK modules (Filters/vtk.module), wrapped for Python as the package
  # `isokd` under build/lib/python3/dist-packages, the layout of ParaView's own site-packages
  # (pvpython: sys.path.insert(0, "<build>/lib/python3/dist-packages")); installed beside paraview's.
  set(isokd_module_files "${CMAKE_CURRENT_SOURCE_DIR}/VtkCore/vtk.module" "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/Rendering/vtk.module")
  set(isokd_requested IsoKD::VtkCore IsoKD::Filters IsoKD::Rendering)
  if(ISOKD_HAVE_PARAVIEW)
    list(APPEND isokd_module_files "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/Representation/vtk.module")
    list(APPEND isokd_requested IsoKD::ParaView)
  endif()
  vtk_module_scan(
    MODULE_FILES ${isokd_module_files}
    REQUEST_MODULES ${isokd_requested}
    PROVIDES_MODULES isokd_vtk_modules
    ENABLE_TESTS OFF)
  vtk_module_build(
    MODULES ${isokd_vtk_modules}
    INSTALL_EXPORT IsoKDVTK
    ARCHIVE_DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY_DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME_DESTINATION ${CMAKE_INSTALL_BINDIR}
    CMAKE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isokd
    LICENSE_DESTINATION share/doc/isokd
    HIERARCHY_DESTINATION ${CMAKE_INSTALL_LIBDIR}/vtk/hierarchy/isokd
    HEADERS_DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isokd-vtk)
  if(ISOKD_HAVE_PARAVIEW)
    vtk_module_wrap_python(
      MODULES ${isokd_vtk_modules}
      TARGET IsoKD::Python
      WRAPPED_MODULES isokd_wrapped_modules
      PYTHON_PACKAGE isokd
      MODULE_DESTINATION ${PARAVIEW_PYTHONPATH}
      CMAKE_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isokd
      LIBRARY_DESTINATION ${CMAKE_INSTALL_LIBDIR}
      BUILD_STATIC OFF
      INSTALL_HEADERS OFF)
    set(ISOKD_PYTHON_BUILD_DIR "${CMAKE_BINARY_DIR}/${PARAVIEW_PYTHONPATH}")
    set(ISOKD_PYTHON_IMPORTS "")
    foreach(module IN LISTS isokd_wrapped_modules)
      string(REPLACE "::" "" library "${module}") # IsoKD::Filters -> IsoKDFilters (LIBRARY_NAME in vtk.module)
      string(APPEND ISOKD_PYTHON_IMPORTS "from .${library} import *  # noqa: F401,F403\n")
    endforeach()
    configure_file(Python/isokd/__init__.py.in "${ISOKD_PYTHON_BUILD_DIR}/isokd/__init__.py" @ONLY)
    # isokd.pyvista: PyVista's front end, pure Python (imported only by `import isokd.pyvista`).
    configure_file(Python/isokd/pyvista.py "${ISOKD_PYTHON_BUILD_DIR}/isokd/pyvista.py" COPYONLY)
    install(FILES "${ISOKD_PYTHON_BUILD_DIR}/isokd/__init__.py" "${ISOKD_PYTHON_BUILD_DIR}/isokd/pyvista.py"
      DESTINATION ${PARAVIEW_PYTHONPATH}/isokd)
    # The ParaView plugin (Plugin/paraview.plugin) over the same modules.
    paraview_plugin_scan(
      PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
      PROVIDES_PLUGINS isokd_plugins
      ENABLE_BY_DEFAULT ON)
    paraview_plugin_build(
      PLUGINS ${isokd_plugins}
      RUNTIME_DESTINATION ${CMAKE_INSTALL_BINDIR}
      LIBRARY_DESTINATION ${CMAKE_INSTALL_LIBDIR}
      LIBRARY_SUBDIRECTORY ${PARAVIEW_PLUGIN_SUBDIR}
      PLUGINS_FILE_NAME isokd.plugins.xml
      AUTOLOAD IsoKD)
  endif()
  # Tests install the project here (install.tree) and use the installed package, Python
  # package and plugin.
  set(ISOKD_TEST_INSTALL_PREFIX "${CMAKE_BINARY_DIR}/Testing/install")
  add_subdirectory(Examples)
  add_subdirectory(Apps)
  add_subdirectory(bench/anchor)
  if(BUILD_TESTING)
    add_subdirectory(Filters/Testing)
    add_subdirectory(Rendering/Testing)
    if(ISOKD_HAVE_PARAVIEW)
      add_subdirectory(Plugin/Testing)
      add_subdirectory(Python/Testing)
    endif()
  endif()
else()
  # Core alone: its targets are exported here (with VTK, vtk_module_build exports them).
  install(EXPORT IsoKDVTK NAMESPACE IsoKD:: FILE IsoKD-targets.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isokd)
endif()

# The package other projects build on: find_package(IsoKD) gives IsoKD::Core and, when built
# with VTK, IsoKD::Filters and IsoKD::Rendering (Examples/CMakeLists.txt is such a project).
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/IsoKDConfig.cmake.in "${CMAKE_BINARY_DIR}/IsoKDConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isokd)
write_basic_package_version_file("${CMAKE_BINARY_DIR}/IsoKDConfigVersion.cmake" COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_BINARY_DIR}/IsoKDConfig.cmake" "${CMAKE_BINARY_DIR}/IsoKDConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/isokd)
