# The contacts of one hand and the times of the device samples its tick used.
string side  # "right" or "left"
uint32 hand  # hand index in the daemon
builtin_interfaces/Time glove_sample  # realtime clock: the tick time minus the sample age
builtin_interfaces/Time tracker_sample  # realtime clock, as glove_sample
bool glove_stale
bool tracker_stale
SensorContact[] sensors
