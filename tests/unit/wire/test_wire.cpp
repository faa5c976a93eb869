// Endpoints parsed and refused, the default socket path, the delimited reader's splits and caps.
// links: handd_wire
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "wire/endpoint.hpp"
#include "wire/framing.hpp"

using namespace handd;

TEST(Endpoint, ParsesAndRejects) {
    auto t = wire::Endpoint::parse("tcp://127.0.0.1:7464");
    EXPECT_EQ(t.kind, wire::Endpoint::Tcp);
    EXPECT_EQ(t.host, "127.0.0.1");
    EXPECT_EQ(t.port, 7464);
    auto u = wire::Endpoint::parse("unix:/run/x.sock");
    EXPECT_EQ(u.kind, wire::Endpoint::Unix);
    EXPECT_EQ(u.path, "/run/x.sock");
    EXPECT_EQ(wire::Endpoint::parse("tcp://[::1]:9").host, "::1");
    EXPECT_THROW(wire::Endpoint::parse("tcp://host"), std::invalid_argument);
    EXPECT_THROW(wire::Endpoint::parse("tcp://host:70000"), std::invalid_argument);
    EXPECT_THROW(wire::Endpoint::parse("udp://x:1"), std::invalid_argument);
    EXPECT_THROW(wire::Endpoint::parse("unix:"), std::invalid_argument);
}

TEST(Endpoint, TlsIsTcpWithTls) {
    const auto t = wire::Endpoint::parse("tls://handd.lab:7465");
    EXPECT_EQ(t.kind, wire::Endpoint::Tcp);
    EXPECT_TRUE(t.tls);
    EXPECT_EQ(t.host, "handd.lab");
    EXPECT_EQ(t.port, 7465);
    EXPECT_EQ(t.toString(), "tls://handd.lab:7465");
    EXPECT_EQ(wire::Endpoint::parse("tls://[::1]:9").toString(), "tls://[::1]:9");
    EXPECT_FALSE(wire::Endpoint::parse("tcp://h:1").tls);
    EXPECT_EQ(wire::Endpoint::parse("tcp://h:1").toString(), "tcp://h:1");
    EXPECT_THROW(wire::Endpoint::parse("tls://host"), std::invalid_argument);
    EXPECT_THROW(wire::Endpoint::parse("tls://:1"), std::invalid_argument);
}

TEST(Endpoint, DefaultSocketPathFollowsEnvironment) {
    setenv("RUNTIME_DIRECTORY", "/run/handd-a:/run/other", 1);
    EXPECT_EQ(wire::defaultUnixSocketPath(), "/run/handd-a/handd.sock");
    unsetenv("RUNTIME_DIRECTORY");
    setenv("XDG_RUNTIME_DIR", "/run/user/1000", 1);
    EXPECT_EQ(wire::defaultUnixSocketPath(), "/run/user/1000/handd.sock");
    unsetenv("XDG_RUNTIME_DIR");
    EXPECT_EQ(wire::defaultUnixSocketPath(), "/run/handd/handd.sock");
}

TEST(Framing, ReaderSplitsAndCaps) {
    wire::DelimitedReader r(300);
    std::string bytes;
    wire::appendVarint(3, bytes);
    bytes += "abc";
    wire::appendVarint(200, bytes);
    bytes += std::string(200, 'x');
    std::string_view m;
    r.append(bytes.data(), 2);
    EXPECT_EQ(r.next(m), wire::DelimitedReader::Status::NeedMore);
    r.append(bytes.data() + 2, bytes.size() - 2);
    ASSERT_EQ(r.next(m), wire::DelimitedReader::Status::Message);
    EXPECT_EQ(m, "abc");
    ASSERT_EQ(r.next(m), wire::DelimitedReader::Status::Message);
    EXPECT_EQ(m.size(), 200u);
    std::string big;
    wire::appendVarint(301, big);
    r.append(big.data(), big.size());
    EXPECT_EQ(r.next(m), wire::DelimitedReader::Status::TooLarge);
    EXPECT_EQ(r.declaredLength(), 301u);
    wire::DelimitedReader bad(300);
    const std::string garbage(11, '\xff');
    bad.append(garbage.data(), garbage.size());
    EXPECT_EQ(bad.next(m), wire::DelimitedReader::Status::BadLength);
}
