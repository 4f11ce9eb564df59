# The Python client (python/mpdqn): its gRPC stubs, generated from proto/ into python/mpdqn/v1
# (not committed), and its pytest suite against real servers. Debian's python3 (/usr/bin),
# which sees python3-grpcio, python3-protobuf, python3-numpy and python3-pytest.
find_program(MPDQN_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(MPDQN_GRPC_PYTHON_PLUGIN grpc_python_plugin)
if(NOT MPDQN_PYTHON3 OR NOT MPDQN_GRPC_PYTHON_PLUGIN)
  message(WARNING "mpdqn: no /usr/bin/python3 or grpc_python_plugin: the Python client's stubs and "
                  "tests are not built (apt-get install python3 protobuf-compiler-grpc)")
  return()
endif()
file(GLOB MPDQN_PROTOS ${PROJECT_SOURCE_DIR}/proto/mpdqn/v1/*.proto)
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_SOURCE_DIR}/mpdqn/v1/__init__.py
  COMMAND ${MPDQN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/generate_stubs.py --force
  DEPENDS ${MPDQN_PROTOS} ${CMAKE_CURRENT_SOURCE_DIR}/generate_stubs.py
  COMMENT "Python gRPC stubs (python/mpdqn/v1)")
add_custom_target(python_stubs ALL DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpdqn/v1/__init__.py)

if(MPDQN_BUILD_TESTS)
  add_test(NAME python_client
           COMMAND ${MPDQN_PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_client PROPERTIES TIMEOUT 600 LABELS python
                       ENVIRONMENT "MPDQN_BUILD_DIR=${CMAKE_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
