# bench_dds (make bench): tick-to-subscriber latency through handd-dds beside a direct client's,
# and handd-dds's CPU, with the real handd at 1 kHz; Cyclone on loopback only.
if(NOT TARGET handd-dds)
    return()
endif()
add_executable(bench_dds bench_dds.cpp)
target_link_libraries(bench_dds PRIVATE handd_test_dds handd_test_daemon handd_client)
add_dependencies(bench_dds handd handd-dds)
