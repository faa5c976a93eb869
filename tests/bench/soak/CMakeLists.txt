# handd_soak: the real daemon for minutes at 1 kHz under 64 clients, some slow or reconnecting:
# missed ticks, jitter, RSS at start and end (docs/reliability.md). Not in CTest.
add_executable(handd_soak handd_soak.cpp)
target_link_libraries(handd_soak PRIVATE handd_client handd_wire Threads::Threads)
