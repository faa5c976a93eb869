// The files handd-web serves over HTTP: the page's own, and three.js from its Debian folder.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace handd::web {

struct StaticRoots {
    std::string page;  // index.html and the page's modules (clients/web/page, installed)
    std::string three; // libjs-three's folder: three.module.js, examples/jsm/...
};

struct StaticFile {
    int status = 200; // 200, or 400 (bad target), 403 (traversal), 404, 413 (too large)
    std::string body; // the file, or a one-line reason
    const char* content_type = "text/plain; charset=utf-8";
};

inline constexpr std::size_t kMaxStaticFileBytes = 8 << 20;
inline constexpr std::size_t kMaxTargetBytes = 1024;

// GET `target` ("/" is the page's index.html; "/three/..." is three.js's folder; anything else
// a file of the page's folder). A query string is ignored. Refused: targets longer than
// kMaxTargetBytes, percent escapes, backslashes, control characters, "." or ".." segments, and
// any file whose real path (symbolic links followed) leaves its root; only regular files of at
// most kMaxStaticFileBytes.
StaticFile serveStatic(const StaticRoots& roots, std::string_view target);

} // namespace handd::web
