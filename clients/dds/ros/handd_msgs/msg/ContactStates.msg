# Every hand's contacts at one tick, and the grasp state of every object a hand holds.
std_msgs/Header header  # stamp: the tick (Frame.tick_wall_ns)
uint64 tick  # Frame.tick
uint64 seq  # Frame.seq
HandContacts[] hands
ObjectGrasp[] objects  # those grasped or held, then each released since the last, as free
