# Runs check_json_outputs.py with Debian's Python; fails (never skips) when it or its jsonschema
# module is missing, saying how to install them.
# -DPYTHON -DSCRIPT -DCLI -DSOURCE_DIR -DWORK_DIR
if(NOT EXISTS "${PYTHON}")
  message(FATAL_ERROR "JsonSchemas: ${PYTHON} not found; install the test dependencies with "
                      "scripts/deps.sh test (Debian packages python3 and python3-jsonschema)")
endif()
execute_process(COMMAND "${PYTHON}" "${SCRIPT}" "${CLI}" "${SOURCE_DIR}" "${WORK_DIR}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "JsonSchemas: failed (${rc}); the schemas and their meaning: docs/contract.md")
endif()
