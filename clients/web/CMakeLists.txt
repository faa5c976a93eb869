# handd-web: the gateway that shows the hand in a browser and to Foxglove-protocol viewers.
# Boost.Beast (header-only, libboost-dev) is compiled in server.cpp alone (with the header only
# it includes, http_session.hpp): it is slow to parse. TLS through OpenSSL (handd_tls policy).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Boost 1.74 REQUIRED)
add_subdirectory(proto)
add_subdirectory(core)
set(HANDD_THREE_DIR /usr/share/javascript/three CACHE PATH
    "three.js's folder (libjs-three) that handd-web serves by default")
add_executable(handd-web main.cpp server.cpp)
# Under ASan + UBSan (clang) server.cpp compiles unoptimised: clang's -O1 over its Beast
# instantiations took 150 s of CPU, two thirds of it the optimiser's, against 47 s at -O0, the
# ASan build's longest file by far; the sanitizers check at -O0 all that they check at -O1.
# handd-web's own work (handd_web_core) and the release build keep their optimisation.
if(HANDD_SANITIZE)
    set_source_files_properties(server.cpp PROPERTIES COMPILE_OPTIONS -O0)
endif()
handd_expose(handd-web ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(handd-web PRIVATE handd_web_core handd_client handd_os handd_tls handd_client_flags
    Boost::headers CLI11::CLI11
    OpenSSL::SSL OpenSSL::Crypto)
# The page: installed under share/handd/web (cmake/install.cmake); a build-tree binary reads it
# from the sources (docs/web.md, --page-dir).
include(GNUInstallDirs)
set(handd_web_page_installed ${CMAKE_INSTALL_FULL_DATADIR}/handd/web)
target_compile_definitions(handd-web PRIVATE
    HANDD_WEB_PAGE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/page"
    HANDD_WEB_PAGE_INSTALLED="${handd_web_page_installed}"
    HANDD_WEB_BINDIR="${CMAKE_INSTALL_FULL_BINDIR}"
    HANDD_WEB_THREE_DIR="${HANDD_THREE_DIR}")
handd_cli_source(main.cpp)
