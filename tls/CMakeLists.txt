# handd_tls: the server side of TLS that handd's tls:// listeners and handd-web share: one
# OpenSSL context policy (TLS 1.2 at least, no compression or renegotiation) and its files.
handd_module(handd_tls ${CMAKE_CURRENT_SOURCE_DIR} PRIVATE OpenSSL::SSL OpenSSL::Crypto)
