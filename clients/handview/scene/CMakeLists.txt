# handd_view_scene: what handview draws where, from a Welcome and a Frame; no GL, so tests
# can project every sensor and object to its pixel.
handd_module(handd_view_scene ${CMAKE_CURRENT_SOURCE_DIR} PUBLIC handd_proto glm::glm)
