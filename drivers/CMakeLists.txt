# drivers: every subfolder with a CMakeLists.txt.
handd_subdirs()
