# handd_view_image: PNG files of RGBA8 images (handview's snapshots, the tests that read them).
find_package(PNG REQUIRED)
handd_module(handd_view_image ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE PNG::PNG)
