# handd_runtime: the fixed-rate loop, latest-sample slots, recorders, config and scene files.
find_package(spdlog REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
handd_module(handd_runtime ${CMAKE_CURRENT_SOURCE_DIR}
    handd_model handd_protocol handd_server handd_drivers_replay spdlog::spdlog tomlplusplus::tomlplusplus CLI11::CLI11
    Threads::Threads)
target_include_directories(handd_runtime PUBLIC ${PROJECT_SOURCE_DIR}/drivers/include)
