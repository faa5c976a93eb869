// handd-web's token files and key checked as handd checks its own (os/secret_file.hpp).
#include "clients/web/core/secret_files.hpp"

#include <stdexcept>

#include <sys/stat.h>

#include "handd/client.hpp"
#include "os/regular_file.hpp"
#include "os/secret_file.hpp"

namespace handd::web {

std::string readSecretTokenFile(const std::string& path) {
    std::string text;
    try {
        os::RegularFile file(path, os::kMaxTokenFileBytes, "token file");
        // The mode of the file opened, not of whatever the path names a moment later.
        struct stat st {};
        if (::fstat(file.fd(), &st) == 0)
            if (const std::string mode = os::permissionProblem(st.st_mode, 077); !mode.empty())
                throw std::runtime_error(path + ": " + mode +
                                         "; expected 0600 or stricter (chmod 600)");
        text = file.readAll();
    } catch (const os::FileError& e) {
        throw std::runtime_error(e.what());
    }
    const std::string token = client::firstLineToken(path, text);
    if (const std::string problem = os::tokenStrengthProblem(token); !problem.empty())
        throw std::runtime_error(path + ": " + problem);
    return token;
}

std::string keyFileProblem(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        return "";
    const std::string mode = os::permissionProblem(st.st_mode, 027);
    return mode.empty()
               ? ""
               : mode + "; expected 0600, or 0640 for a group such as ssl-cert (chmod 600)";
}

} // namespace handd::web
