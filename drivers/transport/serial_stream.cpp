// SerialStream: asio::serial_port reads bounded by run_for, modem lines and flushes by ioctl.
#include "drivers/transport/serial_stream.hpp"

#include <sys/ioctl.h>
#include <termios.h>

#include <cerrno>
#include <system_error>

#include <asio/io_context.hpp>
#include <asio/serial_port.hpp>
#include <asio/write.hpp>

namespace handd::drivers::transport {
namespace {

class SerialStream final : public ByteStream {
public:
    SerialStream(std::string path, const SerialSettings& settings)
        : path_(std::move(path))
        , port_(io_) {
        asio::error_code ec;
        port_.open(path_, ec);
        check(ec, "open");
        using Base = asio::serial_port_base;
        port_.set_option(Base::baud_rate(settings.baud), ec);
        check(ec, "set baud " + std::to_string(settings.baud));
        port_.set_option(Base::character_size(8), ec);
        check(ec, "set 8 data bits");
        port_.set_option(Base::parity(Base::parity::none), ec);
        check(ec, "set no parity");
        port_.set_option(Base::stop_bits(Base::stop_bits::one), ec);
        check(ec, "set one stop bit");
        port_.set_option(Base::flow_control(flowType(settings.flow)), ec);
        check(ec, "set flow control");
    }

    std::size_t read(std::span<std::byte> buffer, std::chrono::milliseconds timeout) override {
        if (eof_ || buffer.empty())
            return 0;
        asio::error_code result;
        std::size_t n = 0;
        bool done = false;
        port_.async_read_some(asio::buffer(buffer.data(), buffer.size()),
                              [&](const asio::error_code& ec, std::size_t count) {
                                  result = ec;
                                  n = count;
                                  done = true;
                              });
        io_.restart();
        io_.run_for(timeout);
        if (!done) {
            // The timeout: cancel and let the aborted handler run before buffer goes away.
            asio::error_code ignored;
            port_.cancel(ignored);
            io_.restart();
            io_.run();
        }
        if (result == asio::error::eof) {
            eof_ = true; // a pty whose master closed hangs up this way
            return n;
        }
        if (result && result != asio::error::operation_aborted)
            throw std::system_error(result, path_ + ": read");
        return n;
    }

    void write(std::span<const std::byte> data) override {
        asio::error_code ec;
        asio::write(port_, asio::buffer(data.data(), data.size()), ec);
        check(ec, "write");
    }

    bool eof() const override { return eof_; }

    void close() override {
        asio::error_code ignored;
        port_.close(ignored);
    }

    void discardInput() override {
        if (port_.is_open())
            ::tcflush(port_.native_handle(), TCIFLUSH);
    }

    bool setRts(bool on) override { return modemLine(TIOCM_RTS, on, "RTS"); }
    bool setDtr(bool on) override { return modemLine(TIOCM_DTR, on, "DTR"); }

private:
    static asio::serial_port_base::flow_control::type flowType(FlowControl flow) {
        using F = asio::serial_port_base::flow_control;
        switch (flow) {
        case FlowControl::Hardware:
            return F::hardware;
        case FlowControl::Software:
            return F::software;
        case FlowControl::None:
            break;
        }
        return F::none;
    }

    void check(const asio::error_code& ec, const std::string& step) const {
        if (ec)
            throw std::system_error(ec, path_ + ": " + step);
    }

    // A pty has no modem lines: the kernel refuses the ioctl, which is "not supported" here
    // rather than a failure of the link.
    bool modemLine(int bit, bool on, const char* name) {
        if (::ioctl(port_.native_handle(), on ? TIOCMBIS : TIOCMBIC, &bit) == 0)
            return true;
        if (errno == ENOTTY || errno == EINVAL)
            return false;
        throw std::system_error(errno, std::generic_category(),
                                path_ + ": set " + std::string(name));
    }

    std::string path_;
    asio::io_context io_;
    asio::serial_port port_;
    bool eof_ = false;
};

} // namespace

std::unique_ptr<ByteStream> openSerial(const std::string& path, const SerialSettings& settings) {
    return std::make_unique<SerialStream>(path, settings);
}

} // namespace handd::drivers::transport
