# One object's grasp state.
uint8 FREE_HAND=1
uint8 GRASPING=2
uint8 SECURE_GRASP=3

int32 id
uint8 grasp  # FREE_HAND, GRASPING or SECURE_GRASP
uint32 hand  # the holder when SECURE_GRASP
