# Scene (from dynamics::Snapshot, header-only), preferences, OSMesa renderer, PNG files, the
# heat map (and the stability atlas's, from analysis). OSMesa is not linked: its headers are
# used here and the library is opened when a renderer first draws (OsMesa.h says why).
sinew_layer(sinew_render)
target_include_directories(sinew_render PRIVATE
  $<TARGET_PROPERTY:PkgConfig::OSMESA,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(sinew_render
  PUBLIC Eigen3::Eigen sinew_io sinew_analysis
  PRIVATE PNG::PNG nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
