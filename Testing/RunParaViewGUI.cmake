# Runs the ParaView GUI on a script (which saves a screenshot and quits), then checks the
# screenshot with pvpython. Variables: PARAVIEW PVPYTHON SCRIPT CHECK PLUGIN INPUT SHOT.
file(REMOVE "${SHOT}")
set(ENV{URBANMESH_PLUGIN} "${PLUGIN}")
set(ENV{URBANMESH_INPUT} "${INPUT}")
set(ENV{URBANMESH_SHOT} "${SHOT}")
execute_process(
  COMMAND "${PARAVIEW}" --dr "--script=${SCRIPT}"
  RESULT_VARIABLE rc TIMEOUT 150)
if(NOT rc EQUAL 0)
  message(WARNING "ParaView exited with '${rc}' (a timeout means it did not quit after the script)")
endif()
if(NOT EXISTS "${SHOT}")
  message(FATAL_ERROR "ParaView (exit ${rc}) wrote no screenshot ${SHOT}")
endif()
execute_process(COMMAND "${PVPYTHON}" "${CHECK}" "${SHOT}" RESULT_VARIABLE ok)
if(NOT ok EQUAL 0)
  message(FATAL_ERROR "the screenshot ${SHOT} looks empty")
endif()
