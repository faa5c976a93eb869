# One object of the scene: its shape, friction and initial pose.
uint8 SHAPE_SPHERE=1
uint8 SHAPE_CYLINDER=2
uint8 SHAPE_BOX=3

int32 id
uint8 shape  # SHAPE_*; a cylinder's axis is its local z
float64 radius
float64 half_height
geometry_msgs/Vector3 half_extents
float64 mu_max
geometry_msgs/Pose initial_pose  # world
