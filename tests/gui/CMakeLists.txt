# GUI tests: QtTest on the offscreen platform with real widgets. Each test function is its own
# CTest test (gui.<Suite>.<function>). Every test gets its own preferences file and settings
# folder, so nothing touches the user's.
# The shared test support is compiled once (a Qt-heavy file: once per suite cost a minute of
# every first build).
add_library(sinew_gui_test_support STATIC GuiTestSupport.cpp)
set_target_properties(sinew_gui_test_support PROPERTIES AUTOMOC ON)
target_link_libraries(sinew_gui_test_support PUBLIC sinew_gui Qt6::Test Qt6::Charts)
target_include_directories(sinew_gui_test_support PUBLIC ${PROJECT_SOURCE_DIR}/src/gui)
target_compile_options(sinew_gui_test_support PRIVATE ${SINEW_WARNINGS})
target_compile_definitions(sinew_gui_test_support PRIVATE SINEW_MODELS="${SINEW_MODELS}")

function(sinew_gui_test suite)
  add_executable(${suite} ${suite}.cpp)
  set_target_properties(${suite} PROPERTIES AUTOMOC ON
                        RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  target_link_libraries(${suite} PRIVATE sinew_gui_test_support)
  target_include_directories(${suite} PRIVATE ${PROJECT_SOURCE_DIR}/src/gui)
  target_compile_options(${suite} PRIVATE ${SINEW_WARNINGS})
  target_compile_definitions(${suite} PRIVATE
    SINEW_MODELS="${SINEW_MODELS}" SINEW_GUI="$<TARGET_FILE:sinew-gui>"
    SINEW_CLI="$<TARGET_FILE:sinew>")
  add_dependencies(${suite} sinew sinew-gui)
  foreach(fn ${ARGN})
    set(_home ${CMAKE_CURRENT_BINARY_DIR}/home/${suite}.${fn})
    add_test(NAME gui.${suite}.${fn} COMMAND ${suite} ${fn})
    # QtTest's own watchdog (5 minutes a test function) follows ctest's limit, so a slow
    # sanitized run stops on the one limit, which the sanitized build raises.
    math(EXPR _watchdog_ms "${SINEW_TEST_TIMEOUT} * 1000")
    set_tests_properties(gui.${suite}.${fn} PROPERTIES TIMEOUT ${SINEW_TEST_TIMEOUT} ENVIRONMENT
      "QT_QPA_PLATFORM=offscreen;SINEW_PREFERENCES=${_home}/preferences.json;XDG_CONFIG_HOME=${_home}/config;QTEST_FUNCTION_TIMEOUT=${_watchdog_ms}")
  endforeach()
endfunction()

# The non-widget core (src/gui/session) on its own: no window, no widget.
sinew_gui_test(SessionTest
  openAFileThenAnotherThatFails editUndoRedo refusedEditLeavesTheDocumentAsItWas
  structuralEditAndItsUndo aPathToARemovedElementIsRefusedCleanly sliderDragMergesIntoOneUndoStep
  resetAndBorrowedSimulation)
sinew_gui_test(ModelTreeTest
  opensTenMuscleModel editEquilibrationTypeThenUndo renameCarriesReferencesAndUndoes
  doubleClickExpandsInsteadOfRenaming attributesEditReparentsAndRefusesACycle invalidValueIsRefused booleanIsCheckBox
  searchFilters selectionHighlightsAndPickSelects namesAreReadableAndTheInspectorIsLive)
sinew_gui_test(EquilibrateTest
  jointAnglesThenF6ThenHoldsStill seedTablesReproduced infeasibleSaysWhyInTheTablesUnits editorRefusesTextAloud
  sliderTurnsAJointFromWhereItIs equilibrationEditorSetsCosts postureStoreAndRecall lockFromJointEditor)
sinew_gui_test(SimulationTest runPauseReset stepAdvancesOneInterval integratorFromTheToolbar perturbedRunLogsTheResponse editStopsARun
  equilibrateDuringARunAsksWhichPosture)
sinew_gui_test(RenderingTest musclePreferenceChangesPixels preferencesCancelRestores
  cameraOrbitPanZoomAndNamedViews zoomIsLimitedAndTheModelIsFramedAgain screenshotMatchesSinewRender)
sinew_gui_test(FilesTest
  brokenFileKeepsCurrentModel recentFileThatFailsLeavesTheListAndNamesShowFolders anotherFileStartsClean
  guideAndDialogsBesideTheView unsavedChangesAreAskedAbout saveKeepsEditsAndIsAtomic
  simulationResultsExportAndReopen recentFilesRemembered commandLineHelp)
sinew_gui_test(TimelineTest scrubReplayAndRunOn nmcoOpensWithItsSamples runFromAStateOutsideTheSamplesStartsAfresh
  nmcoThatDoesNotFitTheModelIsOpenedWithoutSamples)
sinew_gui_test(PlotTest curvesFollowTheSamples curvesRedrawAFewTimesASecondWhileARunGoes
  eigenvaluesOfTheLastStabilityAnalysis coloursLegendTicksAndLabels
  againstAJointAngle previousRunsAreOverlaid lockedDofsAreNotPlotted)
sinew_gui_test(MemoryTest twentyRunsHoldTheMemoryOfTwo)
sinew_gui_test(ShortcutTest undoAndRedoAfterEnterInASpinBox typedTextKeepsItsOwnUndo windowShortcutsFromTheSearchBoxAndTheTree fieldsKeepTheirEditingKeys)

# End to end: the real sinew-gui on an X server (Xvfb) with a window manager (openbox),
# driven by the keyboard (xdotool): the tutorial's posture, F6, Ctrl+S against
# `sinew equilibrate`, shortcuts from text fields, and twenty runs that must not grow memory.
foreach(_program Xvfb:xvfb openbox:openbox xdotool:xdotool xprop:x11-utils python3:python3)
  string(REPLACE ":" ";" _program "${_program}")
  list(GET _program 0 _name)
  list(GET _program 1 _debian)
  string(TOUPPER "SINEW_${_name}" _var)
  find_program(${_var} ${_name})
  if(NOT ${_var})
    sinew_missing("${_name} (the GUI's end-to-end test)" ${_debian})
  endif()
endforeach()
add_test(NAME gui.EndToEnd.tutorialWithTheKeyboard
         COMMAND ${SINEW_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/EndToEnd.py
                 --gui $<TARGET_FILE:sinew-gui> --cli $<TARGET_FILE:sinew>
                 --model ${SINEW_MODELS}/three_link_pendulum_muscles.nmcb
                 --xvfb ${SINEW_XVFB} --wm ${SINEW_OPENBOX} --xdotool ${SINEW_XDOTOOL}
                 --xprop ${SINEW_XPROP} --work ${CMAKE_CURRENT_BINARY_DIR}/EndToEnd)
set_tests_properties(gui.EndToEnd.tutorialWithTheKeyboard PROPERTIES TIMEOUT 300)
sinew_gui_test(PushTest ctrlDragPushesTheRunningModel)
sinew_gui_test(LayoutTest smallWindowsGiveTheViewPriority resetLayoutPutsEveryDockBack)
sinew_gui_test(FeedbackTest treeEditsGainDelayAndSource addMenuAddsASynapseAndDeleteRemovesIt
  feedbackTableEditsAddsAndRemoves plotsShowNeuronOutputsAgainstTime f6AndTheStabilityTableAsTheCliSays)
sinew_gui_test(BuildTest tutorialMusclesGiveTheTutorialsEquilibrium muscleByClickingOnBodies pathPointByClickThenDragged
  deletingSaysWhatRefersToIt bodiesAndDofsFromTheDialogs)
sinew_gui_test(LiveEquilibrationTest dragEndsEquilibratedAtTheLastPostureInOneUndoStep
  burstIsCoalescedAndTheLastPostureWins uncheckedNothingIsEquilibrated
  infeasiblePostureSaysSoInTheStatusBarOnly pendingWorkSurvivesOffCloseAndQuit
  checkBoxIsKeptInThePreferences)
sinew_gui_test(PerturbationEditTest treeEditsAShapeThenARunRecordsItAndUndoRestoresTheFile
  addMenuAddsAPerturbationContextMenuAddsShapesDeleteRemoves plotsOverlayThePerturbationsOfPastRuns)
sinew_gui_test(MostStableTest
  appliesTheStudysPatternAsOneUndoStep cancelledSettingsChangeNothing cancelDuringTheSamplingChangesNothing)
sinew_gui_test(ModeDockTest tableListsTheModesAndTheSelectedOneMovesTheView
  oscillatoryPairMovesAtItsFrequency runEditAndClosingStopTheAnimation delayedFeedbackModesMoveToo)
sinew_gui_test(AtlasDockTest sweepMatchesTheLibraryAndThePictureItsColours
  stopStopsEarlyAndAnotherModelOrClosingWhileItRunsIsSafe clickingACellMovesThereAndEquilibratesAsOneUndoStep)
