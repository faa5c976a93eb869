# Every hand's contacts and every object's grasp state at one tick.
std_msgs/Header header  # stamp: the tick (Frame.tick_wall_ns)
uint64 tick  # Frame.tick
uint64 seq  # Frame.seq
HandContacts[] hands
ObjectGrasp[] objects
