# The daemon's scene, sent on connection and whenever it is replaced.
std_msgs/Header header
uint64 first_seq  # frames from this seq on are of this scene
SceneObject[] objects
