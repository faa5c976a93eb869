// The control and read token files: mode 0600 or stricter, a token of at least 128 bits.
#include "daemon/app/token_file.hpp"

#include <sys/stat.h>

#include "config/config_error.hpp"
#include "os/regular_file.hpp"
#include "os/secret_file.hpp"

namespace handd::app {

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
                    os::permissionProblem(static_cast<unsigned>(st.st_mode), 077);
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
    if (const std::string problem = os::tokenStrengthProblem(token); !problem.empty())
        throw config::ConfigError(where + problem);
    return token;
}

} // namespace handd::app
