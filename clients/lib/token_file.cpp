// A token file's token, as the clients read it: the first line, blanks around it removed; and,
// for the secrets a server holds (handd-web's), handd's own rules for its token files.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "handd/client.hpp"

namespace handd::client {
namespace {

// A token file holds one line; anything larger is not one (as handd's, configuration.md).
constexpr std::size_t kMaxTokenFileBytes = 4096;

// The token of a file's first line (without its line end), blanks around it removed.
std::string lineToken(const std::string& path, const std::string& line) {
    const auto first = line.find_first_not_of(" \t\r");
    const auto last = line.find_last_not_of(" \t\r");
    if (first == std::string::npos)
        throw std::runtime_error(path + ": the first line is empty, not a token");
    return line.substr(first, last - first + 1);
}

bool isBase64(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/' || c == '-' ||
           c == '_';
}

const char* typeName(mode_t mode) {
    switch (mode & S_IFMT) {
    case S_IFDIR:
        return "a directory";
    case S_IFIFO:
        return "a FIFO";
    case S_IFCHR:
        return "a character device";
    case S_IFBLK:
        return "a block device";
    case S_IFSOCK:
        return "a socket";
    default:
        return "not a regular file";
    }
}

} // namespace

std::string readTokenFile(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    if (!in || !std::getline(in, line))
        throw std::runtime_error(path + ": cannot read the token (its first line)");
    return lineToken(path, line);
}

std::string tokenStrengthProblem(std::string_view token) {
    while (!token.empty() && token.back() == '=')
        token.remove_suffix(1);
    const auto isHex = [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; };
    if (!token.empty() && std::all_of(token.begin(), token.end(), isHex))
        return token.size() >= 32 ? "" : "a hex token needs at least 32 digits (128 bits)";
    if (!token.empty() && std::all_of(token.begin(), token.end(), isBase64))
        return token.size() >= 22 ? "" : "a base64 token needs at least 22 characters (128 bits)";
    return "expected at least 32 hex digits or 22 base64 characters (128 bits), e.g. from "
           "`openssl rand -hex 16`";
}

std::string privateModeProblem(unsigned mode, unsigned refused) {
    mode &= 07777;
    const unsigned bad = mode & refused;
    if (bad == 0)
        return "";
    const bool others = (bad & 007) != 0;
    const unsigned who = others ? (bad & 007) : (bad & 070) >> 3;
    const char* what = (who & 4) ? "read" : (who & 2) ? "change" : "run";
    char text[128];
    std::snprintf(text, sizeof text, "mode %04o lets %s %s it", mode,
                  others ? "other users" : "its group", what);
    return text;
}

std::string readSecretTokenFile(const std::string& path) {
    // Non-blocking, so that a FIFO cannot hang the reader; the mode and the type of the file
    // opened, not of whatever the path names a moment later.
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0)
        throw std::runtime_error(path + ": cannot open the token file: " + std::strerror(errno));
    struct stat st {};
    std::string text;
    try {
        if (::fstat(fd, &st) != 0)
            throw std::runtime_error(path +
                                     ": cannot read the token file: " + std::strerror(errno));
        if (!S_ISREG(st.st_mode))
            throw std::runtime_error(path + ": not a regular file (" + typeName(st.st_mode) + ")");
        if (const std::string mode = privateModeProblem(st.st_mode, 077); !mode.empty())
            throw std::runtime_error(path + ": " + mode +
                                     "; expected 0600 or stricter (chmod 600)");
        if (static_cast<std::uint64_t>(st.st_size) > kMaxTokenFileBytes)
            throw std::runtime_error(path + ": " + std::to_string(st.st_size) +
                                     " bytes, not a token file (at most " +
                                     std::to_string(kMaxTokenFileBytes) + ")");
        char buffer[kMaxTokenFileBytes + 1];
        ssize_t n = 0;
        while (text.size() <= kMaxTokenFileBytes && (n = ::read(fd, buffer, sizeof buffer)) != 0) {
            if (n < 0 && errno == EINTR)
                continue;
            if (n < 0)
                throw std::runtime_error(path +
                                         ": cannot read the token file: " + std::strerror(errno));
            text.append(buffer, static_cast<std::size_t>(n));
        }
    } catch (...) {
        ::close(fd);
        throw;
    }
    ::close(fd);
    if (text.size() > kMaxTokenFileBytes)
        throw std::runtime_error(path + ": more than " + std::to_string(kMaxTokenFileBytes) +
                                 " bytes, not a token file");
    const std::string token = lineToken(path, text.substr(0, text.find('\n')));
    if (const std::string problem = tokenStrengthProblem(token); !problem.empty())
        throw std::runtime_error(path + ": " + problem);
    return token;
}

} // namespace handd::client
