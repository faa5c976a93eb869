#What Ascension's trackers share over any transport: the 7-bit word coding, hemispheres, FBB
#addresses, position ranges(the Flock of Birds serial driver and the trakSTAR USB driver).
handd_module(handd_drivers_ascension ${CMAKE_CURRENT_SOURCE_DIR})
