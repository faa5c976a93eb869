# Scripted scenarios of the paper (tests, demo, simulated devices).
handd_module(handd_scenarios ${CMAKE_CURRENT_SOURCE_DIR} handd_model)
