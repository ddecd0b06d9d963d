# Every command of the built `sinew` program, run as a user runs it (CliRunner.h); the
# expected numbers come from the layers themselves.
sinew_test(cli_tests sinew_analysis sinew_render nlohmann_json::nlohmann_json)
add_dependencies(cli_tests sinew)

# Both programs print the version project() gives (generated into sinew/Version.h).
string(REPLACE "." "\\." _version_regex "${PROJECT_VERSION}")
add_test(NAME cli.versionIsTheProjectVersion COMMAND sinew --version)
set_tests_properties(cli.versionIsTheProjectVersion PROPERTIES
  PASS_REGULAR_EXPRESSION "^sinew ${_version_regex}\n?$")
add_test(NAME cli.guiVersionIsTheProjectVersion COMMAND sinew-gui --version)
set_tests_properties(cli.guiVersionIsTheProjectVersion PROPERTIES
  PASS_REGULAR_EXPRESSION "^sinew-gui ${_version_regex}\n?$" ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
