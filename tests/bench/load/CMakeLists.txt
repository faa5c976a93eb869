# handd_load: starts the real daemon and measures latency, loss, CPU and RSS under N clients.
file(GLOB handd_load_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(handd_load ${handd_load_sources})
handd_expose(handd_load ${CMAKE_CURRENT_SOURCE_DIR})
# The wire library (framing, messages; frames are scanned by hand in wire.cpp), and the sim
# scenarios, whose objects the large-scene preset writes into its scene file.
target_link_libraries(handd_load PRIVATE handd_wire handd_sim handd_model handd_test_unit
                                         OpenSSL::SSL OpenSSL::Crypto)
