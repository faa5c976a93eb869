# Tests of the clients: handlog's JSON emitter, handview's scene and snapshots, the Python
# client against the real daemon.
find_package(nlohmann_json REQUIRED)

add_executable(test_frame_json test_frame_json.cpp)
handd_test_pch(test_frame_json)
target_link_libraries(test_frame_json PRIVATE handd_frame_json handd_client handd_recording_session
    nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_frame_json PRIVATE HANDD_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(test_frame_json DISCOVERY_TIMEOUT 60)

# handview: the pure scene step and the stream sources (no GL), then snapshots of the real
# binary against recordings and the real daemon.
add_library(handd_view_testing STATIC scenario_daemon.cpp snapshot_check.cpp)
handd_expose(handd_view_testing ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handd_view_testing PUBLIC handd_client handd_recording_session handd_view_scene handd_view_image)
target_link_libraries(handd_view_testing PRIVATE handd_test_unit # listen_port.hpp
    handd_test_daemon) # execChild, stopChild

add_executable(test_handlog_hands test_handlog_hands.cpp)
handd_test_pch(test_handlog_hands)
target_link_libraries(test_handlog_hands PRIVATE handd_recording_session nlohmann_json::nlohmann_json
    GTest::gtest_main)
target_compile_definitions(test_handlog_hands PRIVATE HANDLOG_BIN="$<TARGET_FILE:handlog>"
    HANDD_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(test_handlog_hands handlog)
gtest_discover_tests(test_handlog_hands DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

add_executable(test_handlog_cli test_handlog_cli.cpp)
handd_test_pch(test_handlog_cli)
target_link_libraries(test_handlog_cli PRIVATE handd_view_testing handd_frame_json
    nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_handlog_cli PRIVATE HANDLOG_BIN="$<TARGET_FILE:handlog>"
    HANDD_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(test_handlog_cli handlog handd)
gtest_discover_tests(test_handlog_cli DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS integration)

add_executable(test_handlog_deltas test_handlog_deltas.cpp)
handd_test_pch(test_handlog_deltas)
target_link_libraries(test_handlog_deltas PRIVATE handd_frame_json handd_recording_session
    handd_view_stream nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_handlog_deltas PRIVATE HANDLOG_BIN="$<TARGET_FILE:handlog>")
add_dependencies(test_handlog_deltas handlog)
gtest_discover_tests(test_handlog_deltas DISCOVERY_TIMEOUT 60)

add_executable(test_view_scene test_view_scene.cpp)
handd_test_pch(test_view_scene)
target_link_libraries(test_view_scene PRIVATE handd_view_stream GTest::gtest_main)
target_compile_definitions(test_view_scene PRIVATE HANDD_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(test_view_scene DISCOVERY_TIMEOUT 60)

add_executable(test_view_hands test_view_hands.cpp)
handd_test_pch(test_view_hands)
target_link_libraries(test_view_hands PRIVATE handd_view_scene handd_recording_session GTest::gtest_main)
target_compile_definitions(test_view_hands PRIVATE HANDD_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(test_view_hands DISCOVERY_TIMEOUT 60)

add_executable(test_view_stream test_view_stream.cpp)
handd_test_pch(test_view_stream)
target_link_libraries(test_view_stream PRIVATE handd_view_stream handd_view_testing GTest::gtest_main)
target_compile_definitions(test_view_stream PRIVATE HANDD_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(test_view_stream handd)
gtest_discover_tests(test_view_stream DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS integration)

# Every client's kept scene against the daemon's object deltas, compared with a client of
# minor 7 (tests/client_seam) at the same seq.
add_executable(test_client_deltas test_client_deltas.cpp)
handd_test_pch(test_client_deltas)
target_link_libraries(test_client_deltas PRIVATE handd_view_stream handd_view_testing
    handd_client_seam handd_test_unit handd_frame_json handd_recording_session nlohmann_json::nlohmann_json
    GTest::gtest_main)
target_compile_definitions(test_client_deltas PRIVATE HANDLOG_BIN="$<TARGET_FILE:handlog>")
add_dependencies(test_client_deltas handlog handd)
gtest_discover_tests(test_client_deltas DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS integration)

add_executable(test_view_snapshot test_view_snapshot.cpp)
handd_test_pch(test_view_snapshot)
target_link_libraries(test_view_snapshot PRIVATE handd_view_testing GTest::gtest_main)
target_compile_definitions(test_view_snapshot PRIVATE
    HANDVIEW_BIN="$<TARGET_FILE:handview>" HANDD_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
add_dependencies(test_view_snapshot handview handd)
gtest_discover_tests(test_view_snapshot DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 180 LABELS integration)

# The Python client and its examples against the real daemon, with Debian's python3 (the
# one python3-protobuf is for) when it is there.
find_program(HANDD_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT HANDD_PYTHON3)
    find_program(HANDD_PYTHON3 python3)
endif()
execute_process(COMMAND ${HANDD_PYTHON3} -c "import google.protobuf"
    RESULT_VARIABLE python_protobuf_missing OUTPUT_QUIET ERROR_QUIET)
if(python_protobuf_missing)
    message(FATAL_ERROR "${HANDD_PYTHON3} has no google.protobuf: install python3-protobuf "
                        "(scripts/install-deps does)")
endif()
add_test(NAME python_client
    COMMAND ${HANDD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_client.py)
set_tests_properties(python_client PROPERTIES TIMEOUT 180 LABELS integration
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/clients/python;HANDD_BIN=$<TARGET_FILE:handd>;HANDD_EXAMPLES=${PROJECT_SOURCE_DIR}/clients/python/examples;HANDD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# The Python client over tls:// (certificates made by the openssl CLI) and the read token.
add_test(NAME python_client_tls
    COMMAND ${HANDD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_tls.py)
set_tests_properties(python_client_tls PROPERTIES TIMEOUT 60 LABELS integration
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/clients/python:${CMAKE_CURRENT_SOURCE_DIR};HANDD_BIN=$<TARGET_FILE:handd>")

# The Python client's kept scene (object deltas), on hand-built frames and a scripted server.
add_test(NAME python_client_scene
    COMMAND ${HANDD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_scene.py)
set_tests_properties(python_client_scene PROPERTIES TIMEOUT 60
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/clients/python")

# The Python client against peers that are not handd, and every parameter set through it.
add_test(NAME python_client_peers
    COMMAND ${HANDD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_peers.py)
set_tests_properties(python_client_peers PROPERTIES TIMEOUT 60 LABELS integration
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/clients/python:${CMAKE_CURRENT_SOURCE_DIR};HANDD_BIN=$<TARGET_FILE:handd>")

# The Python client's hands of a frame (minor 9), on hand-built frames and a one-hand daemon's.
add_test(NAME python_client_hands
    COMMAND ${HANDD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_hands.py)
set_tests_properties(python_client_hands PROPERTIES TIMEOUT 60 LABELS integration
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/clients/python;HANDD_BIN=$<TARGET_FILE:handd>;HANDD_EXAMPLES=${PROJECT_SOURCE_DIR}/clients/python/examples")

# ... and against the real daemon's object deltas, compared with a client of minor 7.
add_test(NAME python_client_deltas
    COMMAND ${HANDD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_deltas.py)
set_tests_properties(python_client_deltas PROPERTIES TIMEOUT 120 LABELS integration
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/clients/python;HANDD_BIN=$<TARGET_FILE:handd>")

# The shipped handd_pb2.py is protoc's output for the tree's proto/ (clients/python/CMakeLists.txt).
add_test(NAME python_pb2_matches_proto
    COMMAND ${CMAKE_COMMAND}
            -DGENERATED=${PROJECT_BINARY_DIR}/clients/python/gen/handd/v1/handd_pb2.py
            -DSHIPPED=${PROJECT_SOURCE_DIR}/clients/python/handd_client/handd_pb2.py
            "-DFIX=cmake --build ${PROJECT_BINARY_DIR} --target handd_python_pb2"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/check_pb2.cmake)

# pip install of clients/python into a fresh venv that sees Debian's python3-protobuf, no index
# (python3-venv, python3-setuptools and python3-wheel from scripts/debian-packages.txt). Not
# in a sanitizer build: nothing of it is compiled, and one run of the source tree at a time
# keeps setuptools' build/ folder of clients/python to one writer.
if(NOT HANDD_SANITIZE)
    add_test(NAME python_client_pip_install
        COMMAND ${HANDD_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_python_install.py)
    set_tests_properties(python_client_pip_install PROPERTIES TIMEOUT 300 LABELS integration
        ENVIRONMENT "HANDD_BIN=$<TARGET_FILE:handd>;HANDD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# Every client's command line: --version, usage errors exit 2, range checks, handd-web's and
# handd-dds's refusal of an endpoint that can never parse (the real binaries, no daemon).
add_executable(test_client_cli test_client_cli.cpp)
handd_test_pch(test_client_cli)
target_link_libraries(test_client_cli PRIVATE handd_test_daemon GTest::gtest_main)
target_compile_definitions(test_client_cli PRIVATE HANDVIEW_BIN="$<TARGET_FILE:handview>")
add_dependencies(test_client_cli handd handctl handlog handview)
if(TARGET handd-web)
    target_compile_definitions(test_client_cli PRIVATE HANDD_WEB_BIN="$<TARGET_FILE:handd-web>")
    add_dependencies(test_client_cli handd-web)
endif()
if(TARGET handd-dds)
    # LoopbackDds (tests/dds) keeps the bridge's DDS on this machine.
    target_link_libraries(test_client_cli PRIVATE handd_test_dds)
    target_compile_definitions(test_client_cli PRIVATE HANDD_DDS_BIN="$<TARGET_FILE:handd-dds>")
    add_dependencies(test_client_cli handd-dds)
endif()
gtest_discover_tests(test_client_cli DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120 LABELS integration)
