# GUI tests: QtTest on the offscreen platform with real widgets. Each test function is its own
# CTest test (gui.<Suite>.<function>). Every test gets its own preferences file and settings
# folder, so nothing touches the user's.
function(sinew_gui_test suite)
  add_executable(${suite} ${suite}.cpp GuiTestSupport.cpp)
  set_target_properties(${suite} PROPERTIES AUTOMOC ON
                        RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${suite} PRIVATE sinew_gui Qt6::Test Qt6::Charts)
  target_include_directories(${suite} PRIVATE ${PROJECT_SOURCE_DIR}/src/gui)
  target_compile_options(${suite} PRIVATE ${SINEW_WARNINGS})
  target_compile_definitions(${suite} PRIVATE
    SINEW_MODELS="${SINEW_MODELS}" SINEW_GUI="$<TARGET_FILE:sinew-gui>"
    SINEW_CLI="$<TARGET_FILE:sinew>")
  add_dependencies(${suite} sinew sinew-gui)
  foreach(fn ${ARGN})
    set(_home ${CMAKE_CURRENT_BINARY_DIR}/home/${suite}.${fn})
    add_test(NAME gui.${suite}.${fn} COMMAND ${suite} ${fn})
    set_tests_properties(gui.${suite}.${fn} PROPERTIES TIMEOUT 240 ENVIRONMENT
      "QT_QPA_PLATFORM=offscreen;SINEW_PREFERENCES=${_home}/preferences.json;XDG_CONFIG_HOME=${_home}/config")
  endforeach()
endfunction()

sinew_gui_test(ModelTreeTest
  opensTenMuscleModel editEquilibrationTypeThenUndo renameCarriesReferencesAndUndoes
  doubleClickExpandsInsteadOfRenaming attributesEditReparentsAndRefusesACycle invalidValueIsRefused booleanIsCheckBox
  searchFilters selectionHighlightsAndPickSelects)
sinew_gui_test(EquilibrateTest
  jointAnglesThenF6ThenHoldsStill seedTablesReproduced equilibrationEditorSetsCosts postureStoreAndRecall lockFromJointEditor)
sinew_gui_test(SimulationTest runPauseReset stepAdvancesOneInterval integratorFromTheToolbar editStopsARun)
sinew_gui_test(RenderingTest musclePreferenceChangesPixels preferencesCancelRestores
  cameraOrbitPanZoomAndNamedViews screenshotMatchesSinewRender)
sinew_gui_test(FilesTest
  brokenFileKeepsCurrentModel unsavedChangesAreAskedAbout saveKeepsEditsAndIsAtomic
  simulationResultsExportAndReopen recentFilesRemembered commandLineHelp)
sinew_gui_test(TimelineTest scrubReplayAndRunOn nmcoOpensWithItsSamples runFromAStateOutsideTheSamplesStartsAfresh
  nmcoThatDoesNotFitTheModelIsOpenedWithoutSamples)
sinew_gui_test(PlotTest curvesFollowTheSamples eigenvaluesOfTheLastStabilityAnalysis lockedDofsAreNotPlotted)
sinew_gui_test(MemoryTest twentyRunsHoldTheMemoryOfTwo)
sinew_gui_test(ShortcutTest undoAndRedoAfterEnterInASpinBox typedTextKeepsItsOwnUndo windowShortcutsFromTheSearchBoxAndTheTree fieldsKeepTheirEditingKeys)
