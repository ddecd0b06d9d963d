# The Qt 6 Widgets application: the sinew_gui library (every widget, and in session/ the
# non-widget core: ModelSession, SimulationController, SnapshotCommand, DocumentSync) and the
# sinew-gui executable (app/main.cpp) at the build folder's top level.
set(CMAKE_AUTOMOC ON)
sinew_layer(sinew_gui)
file(GLOB _session_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/session/*.cpp)
target_sources(sinew_gui PRIVATE ${_session_sources})
target_link_libraries(sinew_gui
  PUBLIC sinew_model sinew_dynamics sinew_analysis sinew_render Qt6::Widgets Qt6::Charts nlohmann_json::nlohmann_json)

# Help -> Sinew Guide opens the docs of the sources this build came from (or an installed copy).
target_compile_definitions(sinew_gui PRIVATE SINEW_DOCS_DIR="${PROJECT_SOURCE_DIR}/docs")

add_executable(sinew-gui app/main.cpp)
target_compile_options(sinew-gui PRIVATE ${SINEW_WARNINGS})
target_link_libraries(sinew-gui PRIVATE sinew_gui)
# --version and Help -> About show the version CMake generates (sinew/Version.h).
target_link_libraries(sinew-gui PRIVATE sinew_version)
