# handd_web_core: what handd-web does apart from the network: channels and schemas, the
# per-connection outbox, the scene update, the handd source, the static files, the secret files.
handd_module(handd_web_core ${CMAKE_CURRENT_SOURCE_DIR}
    PUBLIC handd_proto handd_web_schemas handd_pacing
    PRIVATE handd_client handd_os nlohmann_json::nlohmann_json)
# The kernel's tcp_info (with tcpi_bytes_acked, which glibc's lacks) clashes with glibc's
# <netinet/tcp.h> in one translation unit: this file is compiled on its own.
set_source_files_properties(tcp_acked.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
