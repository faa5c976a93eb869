# An object's grasp state changed.
std_msgs/Header header  # stamp: the event time on the realtime clock
int32 object_id
uint8 from_state  # ObjectGrasp constants
uint8 to_state  # ObjectGrasp constants
uint32 hand  # the hand of to_state
uint32 from_hand  # the hand of from_state
uint64 seq  # the frame seq of the change
