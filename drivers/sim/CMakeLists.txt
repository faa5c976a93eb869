# Simulated glove and tracker driven by a scripted scenario (the embedded default devices).
handd_module(handd_drivers_sim ${CMAKE_CURRENT_SOURCE_DIR} handd_model handd_scenarios Threads::Threads)
target_include_directories(handd_drivers_sim PUBLIC ${PROJECT_SOURCE_DIR}/drivers/include)
