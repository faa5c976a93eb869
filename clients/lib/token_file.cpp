// A token file's token, as the clients' --read-token-file and --token-file read it.
#include <fstream>
#include <stdexcept>
#include <string>

#include "handd/client.hpp"

namespace handd::client {

std::string readTokenFile(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    if (!in || !std::getline(in, line))
        throw std::runtime_error(path + ": cannot read the token (its first line)");
    const auto first = line.find_first_not_of(" \t\r");
    const auto last = line.find_last_not_of(" \t\r");
    if (first == std::string::npos)
        throw std::runtime_error(path + ": the first line is empty, not a token");
    return line.substr(first, last - first + 1);
}

} // namespace handd::client
