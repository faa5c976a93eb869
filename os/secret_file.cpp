// The rules for secrets kept in files: who may read them, and how long a token must be.
#include "os/secret_file.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <utility>

namespace handd::os {
namespace {

bool isBase64(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '/' || c == '-' ||
           c == '_';
}

} // namespace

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

} // namespace handd::os
