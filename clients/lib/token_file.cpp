// A token file's token, as the clients read it: the first line, blanks around it removed.
#include <fstream>
#include <stdexcept>
#include <string>

#include "handd/client.hpp"

namespace handd::client {

std::string firstLineToken(const std::string& path, std::string_view text) {
    const std::string_view line = text.substr(0, text.find('\n'));
    const auto first = line.find_first_not_of(" \t\r");
    const auto last = line.find_last_not_of(" \t\r");
    if (first == std::string_view::npos)
        throw std::runtime_error(path + ": the first line is empty, not a token");
    return std::string(line.substr(first, last - first + 1));
}

std::string readTokenFile(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    if (!in || !std::getline(in, line))
        throw std::runtime_error(path + ": cannot read the token (its first line)");
    return firstLineToken(path, line);
}

} // namespace handd::client
