# handd_web_core: what handd-web does apart from the network: channels and schemas, the
# per-connection outbox, the scene update, the handd source, the static files.
handd_module(handd_web_core ${CMAKE_CURRENT_SOURCE_DIR}
    PUBLIC handd_proto handd_web_schemas
    PRIVATE handd_client nlohmann_json::nlohmann_json)
