# One sensor's virtual contact this tick (its first object's; docs/dds.md).
uint8 STATE_FREE=1
uint8 STATE_CORRECTION=2
uint8 STATE_CONTACT=3

int32 index  # sensor index, as in the hand model
uint8 state  # STATE_*
uint8 transition  # last transition of Fig. 8: 1 none, 2..9 A..H
int32 object_id  # -1 when free
float64 mu  # |Ft| / Fc; +inf when Fc is at or below epsilon
float64 mu_max  # the object's static friction (the default when it gives none)
float64 fc
float64 fn
float64 ft_norm
geometry_msgs/Point corrected_centre  # world, m
geometry_msgs/Vector3 normal  # zero when free
bool limit_reached  # a joint limit stopped the posture correction
