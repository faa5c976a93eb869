// handd_fuzz_corpus KIND OUTDIR CAPTURE...: seed files for one fuzz target from the captures.
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "tests/fuzz/fuzz_seeds.hpp"

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: handd_fuzz_corpus KIND OUTDIR CAPTURE...\n");
        return 2;
    }
    const std::string kind = argv[1];
    const std::filesystem::path out = argv[2];
    std::filesystem::create_directories(out);
    int written = 0;
    for (int i = 3; i < argc; ++i) {
        const auto capture = handd::fake::readCapture(argv[i]);
        if (handd::fuzz::captureKind(capture) != kind)
            continue;
        const auto name = std::filesystem::path(argv[i]).stem().string();
        const auto bytes = handd::fuzz::seed(capture, handd::fuzz::configByte(capture), 63);
        std::ofstream(out / ("seed-" + name), std::ios::binary)
            .write(reinterpret_cast<const char*>(bytes.data()),
                   static_cast<std::streamsize>(bytes.size()));
        ++written;
    }
    std::printf("%s: %d seeds in %s\n", kind.c_str(), written, out.c_str());
    return 0;
}
