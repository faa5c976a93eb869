#handd_pacing : how many frames a paced sender keeps on their way, from when they come back
#(the daemon 's paced LATEST sessions by FrameRead, the gateway' s WebSockets by TCP's acks).
handd_module(handd_pacing ${CMAKE_CURRENT_SOURCE_DIR})
