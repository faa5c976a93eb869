// handd-web's secret files, by handd's rules: its token files and its TLS private key.
#pragma once

#include <string>

namespace handd::web {

// The token of a token file (--viewer-token-file, --read-token-file, --token-file) as handd
// reads its own (docs/configuration.md): a regular file (a FIFO is refused, not waited on) of
// at most 4 KiB, mode 0600 or stricter, its first line's token (blanks around it removed) of
// at least 128 bits. Throws std::runtime_error naming the file and what is wrong.
std::string readSecretTokenFile(const std::string& path);

// "" when --tls-key's mode keeps it from others and from its group's writes (a group may read
// it: Debian's ssl-cert), or when it cannot be stat'ed (the TLS set-up says why it cannot be
// read); else why not.
std::string keyFileProblem(const std::string& path);

} // namespace handd::web
