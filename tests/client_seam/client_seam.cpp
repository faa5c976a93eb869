// The test seam: Client's friend TestSeam reaches its Impl.
#include "tests/client_seam/client_seam.hpp"

#include "clients/lib/client_impl.hpp"

namespace handd::client {

struct TestSeam {
    static Client::Impl& impl(Client& client) { return *client.impl_; }
};

} // namespace handd::client

namespace handd::testing {

void sendRaw(client::Client& client, std::string_view bytes) {
    client::TestSeam::impl(client).send(bytes);
}

void connectAsMajor(client::Client& client, std::string_view endpoint, std::uint32_t major,
                    const client::Options& options) {
    client::TestSeam::impl(client).protocol_major = major;
    client.connect(endpoint, options);
}

void connectAsMinor(client::Client& client, std::string_view endpoint, std::uint32_t minor,
                    const client::Options& options) {
    client::TestSeam::impl(client).protocol_minor = minor;
    client.connect(endpoint, options);
}

} // namespace handd::testing
