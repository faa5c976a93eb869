// Cyclone DDS kept on this machine for a test (a CYCLONEDDS_URI of loopback, unicast to
// 127.0.0.1, a domain of its own), and handd-dds run as a child process in it.
#pragma once

#include <cstdint>
#include <string>

#include <sys/types.h>

namespace handd::testing {

// Writes the XML into a temporary folder and sets CYCLONEDDS_URI to it in this process (and
// so in every child): lo only, multicast off, the peers 127.0.0.1. Call before any DDS
// entity exists. The domain id is this process's own (the tests of a ctest -j run each have
// their own ports).
class LoopbackDds {
public:
    LoopbackDds();
    ~LoopbackDds();
    LoopbackDds(const LoopbackDds&) = delete;
    LoopbackDds& operator=(const LoopbackDds&) = delete;

    std::uint32_t domain() const { return domain_; }
    const std::string& dir() const { return dir_; }
    const std::string& xml() const { return xml_; }

private:
    std::string dir_, xml_;
    std::uint32_t domain_ = 0;
};

// handd-dds --config FILE with `config_text` written to FILE; stopped (SIGTERM) at the end.
class BridgeProcess {
public:
    BridgeProcess(const std::string& dir, const std::string& config_text);
    ~BridgeProcess();
    BridgeProcess(const BridgeProcess&) = delete;
    BridgeProcess& operator=(const BridgeProcess&) = delete;

    std::string log() const;
    bool running();
    pid_t pid() const { return pid_; }
    // SIGTERM, and the exit status (-1: killed after 10 s).
    int stop();

private:
    std::string dir_;
    pid_t pid_ = -1;
};

} // namespace handd::testing
