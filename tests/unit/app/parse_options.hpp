// The options tests' helpers: a file in the test's temp directory, and handd's flags parsed.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "daemon/app/options.hpp"

namespace handd::testing {

inline std::string writeTemp(const std::string& name, const std::string& text) {
    const std::string path = ::testing::TempDir() + name;
    std::ofstream(path) << text;
    return path;
}

// `args` as handd's command line after its name (version "1.2.3").
inline app::ParseOutcome parse(std::vector<std::string> args) {
    args.insert(args.begin(), "handd");
    std::vector<const char*> argv;
    for (const auto& a : args)
        argv.push_back(a.c_str());
    return app::parseOptions(static_cast<int>(argv.size()), argv.data(), "1.2.3");
}

} // namespace handd::testing
