// The control and read token files: mode 0600 or stricter, a token of at least 128 bits.
#include "daemon/app/token_file.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <utility>

#include <sys/stat.h>

#include "config/config_error.hpp"
#include "os/regular_file.hpp"

namespace handd::app {
namespace {

bool isBase64(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/' || c == '-' ||
           c == '_';
}

} // namespace

std::string tokenProblem(std::string_view token) {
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

std::string permissionProblem(unsigned mode, unsigned refused) {
    const unsigned bad = mode & refused;
    if (bad == 0)
        return "";
    const bool group = (bad & 070) != 0, others = (bad & 007) != 0;
    const unsigned rwx = ((bad >> 3) | bad) & 7;
    std::string verbs;
    for (const auto& [bit, verb] : {std::pair{4u, "read"}, {2u, "write"}, {1u, "execute"}})
        if (rwx & bit)
            verbs += (verbs.empty() ? "" : " and ") + std::string(verb);
    char octal[8];
    std::snprintf(octal, sizeof(octal), "%04o", mode & 07777);
    return std::string("mode ") + octal + " lets " +
           (group && others ? "its group and others"
            : group         ? "its group"
                            : "others") +
           " " + verbs + " it";
}

std::string readTokenFile(const std::string& path, const std::string& origin) {
    const std::string where =
        origin.empty() ? path + ": token file: " : origin + ": " + path + ": ";
    std::string text;
    try {
        os::RegularFile file(path, kMaxTokenFileBytes, "token file");
        // The mode of the file opened, not of whatever the path names a moment later.
        struct stat st {};
        if (::fstat(file.fd(), &st) == 0)
            if (const std::string problem =
                    permissionProblem(static_cast<unsigned>(st.st_mode), 077);
                !problem.empty())
                throw config::ConfigError(where + problem +
                                          "; expected 0600 or stricter (chmod 600)");
        text = file.readAll();
    } catch (const os::FileError& e) {
        throw config::ConfigError(origin.empty() ? e.what() : origin + ": " + e.what());
    }
    std::string token = text.substr(0, text.find('\n'));
    while (!token.empty() && (token.back() == '\r' || token.back() == ' '))
        token.pop_back();
    if (const std::string problem = tokenProblem(token); !problem.empty())
        throw config::ConfigError(where + problem);
    return token;
}

} // namespace handd::app
