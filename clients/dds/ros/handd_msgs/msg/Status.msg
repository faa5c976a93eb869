# The daemon as handd-dds sees it: connection, loop and devices.
std_msgs/Header header  # stamp: when handd-dds published it
bool daemon_connected
string endpoint
string daemon_version
float64 tick_rate_hz
uint64 last_tick
uint32 hands
uint64 reconnects  # handd-dds's reconnections to the daemon
uint64 frames_dropped  # frames the daemon dropped for handd-dds
DeviceHealth[] devices
