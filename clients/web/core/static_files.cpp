// Target checks, path resolution inside a root, bounded reads, MIME types.
#include "clients/web/core/static_files.hpp"

#include <cerrno>
#include <climits>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace handd::web {

namespace {

StaticFile refuse(int status, std::string why) {
    StaticFile f;
    f.status = status;
    f.body = std::move(why) + "\n";
    return f;
}

const char* mimeOf(std::string_view path) {
    const auto dot = path.rfind('.');
    const std::string_view ext = dot == std::string_view::npos ? "" : path.substr(dot);
    if (ext == ".html")
        return "text/html; charset=utf-8";
    if (ext == ".js" || ext == ".mjs")
        return "text/javascript; charset=utf-8";
    if (ext == ".css")
        return "text/css; charset=utf-8";
    if (ext == ".json")
        return "application/json";
    if (ext == ".png")
        return "image/png";
    if (ext == ".svg")
        return "image/svg+xml";
    return "application/octet-stream";
}

std::string realPath(const std::string& path) {
    char buffer[PATH_MAX];
    return ::realpath(path.c_str(), buffer) != nullptr ? std::string(buffer) : std::string();
}

} // namespace

StaticFile serveStatic(const StaticRoots& roots, std::string_view target) {
    if (target.size() > kMaxTargetBytes)
        return refuse(400, "target too long");
    if (const auto q = target.find('?'); q != std::string_view::npos)
        target = target.substr(0, q);
    if (target.empty() || target.front() != '/')
        return refuse(400, "target must be an absolute path");
    for (const char c : target)
        if (c == '%' || c == '\\' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
            return refuse(400, "escapes and control characters are not served");
    // Every segment checked, so that neither "/a/../b" nor "/a/./b" nor "//" gets through.
    for (std::size_t i = 1; i <= target.size();) {
        const auto end = std::min(target.find('/', i), target.size());
        const std::string_view segment = target.substr(i, end - i);
        if (segment == "." || segment == ".." || (segment.empty() && end != target.size()))
            return refuse(403, "path traversal refused");
        i = end + 1;
    }
    std::string root = roots.page;
    std::string rel(target.substr(1));
    if (rel.empty())
        rel = "index.html";
    else if (rel.rfind("three/", 0) == 0) {
        root = roots.three;
        rel = rel.substr(6);
    }
    const std::string real_root = realPath(root);
    if (real_root.empty())
        return refuse(404, "not found");
    const std::string real = realPath(real_root + "/" + rel);
    if (real.empty())
        return refuse(404, "not found");
    if (real.compare(0, real_root.size() + 1, real_root + "/") != 0)
        return refuse(403, "outside the served folder");
    // Non-blocking open and fstat on the open file: no FIFO or device can hold the gateway.
    const int fd = ::open(real.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
        return refuse(404, "not found");
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        return refuse(404, "not found");
    }
    if (static_cast<std::size_t>(st.st_size) > kMaxStaticFileBytes) {
        ::close(fd);
        return refuse(413, "file too large");
    }
    StaticFile f;
    f.body.resize(static_cast<std::size_t>(st.st_size));
    std::size_t got = 0;
    while (got < f.body.size()) {
        const ssize_t n = ::read(fd, f.body.data() + got, f.body.size() - got);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0)
            break;
        got += static_cast<std::size_t>(n);
    }
    ::close(fd);
    f.body.resize(got);
    f.content_type = mimeOf(real);
    return f;
}

} // namespace handd::web
