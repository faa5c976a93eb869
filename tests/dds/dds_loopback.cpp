// The loopback-only Cyclone configuration and the handd-dds child process.
#include "tests/dds/dds_loopback.hpp"
#include "tests/integration/daemon_process.hpp"

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace handd::testing {

namespace {

// Cyclone DDS 0.10's schema: General/Interfaces/NetworkInterface picks the interface,
// AllowMulticast false makes discovery unicast, to Discovery/Peers alone; participant
// indices give each participant of the host a port the peers' list reaches.
constexpr const char* kXml = R"(<?xml version="1.0" encoding="UTF-8"?>
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain Id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
    </General>
    <Discovery>
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>
      <Peers>
        <Peer Address="127.0.0.1"/>
      </Peers>
    </Discovery>
  </Domain>
</CycloneDDS>
)";

} // namespace

LoopbackDds::LoopbackDds() {
    char tmpl[] = "/tmp/handd-dds-XXXXXX";
    if (mkdtemp(tmpl) == nullptr)
        throw std::runtime_error("mkdtemp failed");
    dir_ = tmpl;
    xml_ = dir_ + "/cyclonedds.xml";
    std::ofstream(xml_) << kXml;
    setenv("CYCLONEDDS_URI", ("file://" + xml_).c_str(), 1);
    // Domains 1..200: port 7400 + 250 * domain and up, one per test process.
    domain_ = 1 + static_cast<std::uint32_t>(getpid()) % 200;
}

LoopbackDds::~LoopbackDds() {
    std::remove(xml_.c_str());
    rmdir(dir_.c_str());
}

BridgeProcess::BridgeProcess(const std::string& dir, const std::string& config_text)
    : dir_(dir) {
    const std::string config = dir_ + "/handd-dds.toml";
    std::ofstream(config) << config_text;
    const std::string log = dir_ + "/handd-dds.log";
    pid_ = fork();
    if (pid_ == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        FILE* f = std::fopen(log.c_str(), "w");
        if (f != nullptr) {
            dup2(fileno(f), 1);
            dup2(fileno(f), 2);
        }
        std::vector<std::string> args = {HANDD_DDS_BIN, "--config", config};
        execChild(std::move(args));
    }
}

BridgeProcess::~BridgeProcess() {
    stop();
    std::remove((dir_ + "/handd-dds.toml").c_str());
    std::remove((dir_ + "/handd-dds.log").c_str());
}

std::string BridgeProcess::log() const {
    std::ifstream in(dir_ + "/handd-dds.log");
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

bool BridgeProcess::running() {
    int status = 0;
    return pid_ > 0 && waitpid(pid_, &status, WNOHANG) == 0;
}

int BridgeProcess::stop() {
    return stopChild(pid_, SIGTERM, 10000);
}

} // namespace handd::testing
