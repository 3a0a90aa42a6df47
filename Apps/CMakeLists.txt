# Command-line tool `isokd` and the small VTK-based file layer it reads and writes through.
# VTK is used here only for file formats; every algorithm comes from IsoKD::Core.
add_library(IsoKDIO IO/DeclaredSize.cxx IO/SafeOutput.cxx IO/VolumeFile.cxx)
add_library(IsoKD::IO ALIAS IsoKDIO)
target_include_directories(IsoKDIO PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/IO)
target_link_libraries(IsoKDIO
  PUBLIC IsoKD::Core VTK::CommonCore VTK::CommonDataModel
  PRIVATE IsoKD::VtkCore VTK::IOXML VTK::IOImage VTK::CommonExecutionModel)
target_compile_options(IsoKDIO PRIVATE -Wall -Wextra)

add_executable(isokd
  isokd/main.cxx
  isokd/CameraOption.cxx
  isokd/CommonOptions.cxx
  isokd/GenerateCommand.cxx
  isokd/PickCommand.cxx
  isokd/ProgressLine.cxx
  isokd/RenderSetup.cxx
  isokd/RenderCommand.cxx
  isokd/StatsCommand.cxx
  isokd/VerifyCommand.cxx)
target_link_libraries(isokd PRIVATE IsoKD::IO CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(isokd PRIVATE -Wall -Wextra)
# Relocatable installs: the tool finds the IsoKD libraries relative to itself.
set_target_properties(isokd PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set_target_properties(IsoKDIO PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS isokd IsoKDIO)

if(BUILD_TESTING)
  add_subdirectory(Testing)
endif()
