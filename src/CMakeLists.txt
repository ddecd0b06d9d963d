# One library per layer, linked in one direction only:
#   io <- model <- physiology <- dynamics <- analysis <- render (scene from dynamics, the atlas's
#   heat map from analysis) ; gui, CLI on top.
function(sinew_layer name)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_library(${name} STATIC ${_sources})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_compile_options(${name} PRIVATE ${SINEW_WARNINGS})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

foreach(layer io model physiology dynamics analysis render gui)
  add_subdirectory(${layer})
endforeach()
# The Python module (import sinew, from build/python).
add_subdirectory(python)
