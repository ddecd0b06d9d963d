# Scene (from dynamics::Snapshot, header-only), preferences, OSMesa renderer, PNG files, the
# heat map (and the stability atlas's, from analysis).
sinew_layer(sinew_render)
target_link_libraries(sinew_render
  PUBLIC Eigen3::Eigen sinew_io sinew_analysis
  PRIVATE PkgConfig::OSMESA PNG::PNG nlohmann_json::nlohmann_json)
