// Emulated CyberGlove I/II: binary queries/sets, ASCII lines, 'G' polls, 'S' stream, e s / e g.
#include <map>
#include <string>

#include "tools/handd_fake/emu_math.hpp"
#include "tools/handd_fake/emulated_device.hpp"

namespace handd::fake {
namespace {

class CyberGloveEmu final : public EmulatedDevice {
public:
    CyberGloveEmu(const DeviceOptions& base, CyberGloveOptions o)
        : base_(base)
        , sensors_(o.sensors)
        , name_(std::move(o.name)) {
        powerOn();
    }

    std::string_view name() const override { return name_; }

    void powerOn() override {
        streaming_ = false;
        timestamp_ = false;
        status_ = false;
        period_s_ = base_.rate_hz > 0 ? 1.0 / base_.rate_hz : 0.01;
        command_.clear();
        line_.clear();
    }

    double period() const override { return period_s_; }

    std::vector<std::uint8_t> streamCommands() const override { return {'S'}; }

    std::string captureConfig() const override {
        return "channels=" + std::to_string(sensors_) + " timestamp=" + std::to_string(timestamp_) +
               " status=" + std::to_string(status_);
    }

    void input(std::span<const std::uint8_t> bytes, double t, Emission& out) override {
        for (std::uint8_t b : bytes)
            inputByte(b, t, out);
    }

    void tick(double t, Emission& out) override {
        while (streaming_ && next_due_ <= t) {
            record('S', next_due_, out);
            next_due_ += period_s_;
        }
    }

    bool control(const std::vector<std::string>& words, std::string& error) override {
        int ch = 0;
        long value = 0;
        if (words.size() == 3 && words[0] == "set" && parseIndexValue(words, ch, value)) {
            if (ch < 0 || ch >= sensors_ || value < 1 || value > 254) {
                error = "cyberglove: set CHANNEL(0.." + std::to_string(sensors_ - 1) +
                        ") VALUE(1..254)";
                return false;
            }
            held_[ch] = static_cast<std::uint8_t>(value);
            return true;
        }
        if (words.size() == 2 && words[0] == "error" && (words[1] == "s" || words[1] == "g")) {
            pending_error_ = words[1][0];
            return true;
        }
        if (words.size() == 2 && words[0] == "hand" &&
            (words[1] == "left" || words[1] == "right")) {
            left_ = words[1] == "left";
            return true;
        }
        error = "cyberglove understands: set CH VALUE, error s|g, hand left|right";
        return false;
    }

private:
    // A command is complete when its letter has all its argument bytes.
    static std::size_t argumentBytes(std::uint8_t letter) {
        switch (letter) {
        case '?':
        case '^':
        case 'N':
        case 'D':
        case 'U':
        case 'F':
        case 'Q':
        case 'L':
        case 'J':
        case 'W':
        case 'B':
            return 1;
        case 'M':
        case 'P':
            return 3;
        case 'T':
            return 4;
        default:
            return 0;
        }
    }

    void inputByte(std::uint8_t b, double t, Emission& out) {
        if (!line_.empty() || (command_.empty() && b >= 'a' && b <= 'z')) {
            asciiByte(b, out);
            return;
        }
        command_.push_back(b);
        if (command_.size() < 1 + argumentBytes(command_[0]))
            return;
        execute(t, out);
        command_.clear();
    }

    void execute(double t, Emission& out) {
        const std::uint8_t letter = command_[0];
        switch (letter) {
        case 0x03:
            streaming_ = false;
            return;
        case '^':
            if (command_[1] == 'c')
                streaming_ = false;
            else
                out.add({'^', command_[1], '\r', '\n', 0});
            return;
        case '?':
            query(command_[1], out);
            return;
        case 'G':
            record('G', t, out);
            return;
        case 'S':
            streaming_ = true;
            next_due_ = t;
            return;
        case 'D':
            timestamp_ = command_[1] != 0;
            break;
        case 'U':
            status_ = command_[1] != 0;
            break;
        default:
            if (argumentBytes(letter) == 0)
                return; // unknown one-letter commands are ignored
        }
        out.add({letter, 0});
    }

    void query(std::uint8_t letter, Emission& out) {
        out.add({'?', letter});
        switch (letter) {
        case 'G':
            out.add({3});
            break;
        case 'S':
            out.add({static_cast<std::uint8_t>(sensors_)});
            break;
        case 'N': // N is acknowledged and ignored, as by the gloves Shadow Robot's driver read
            out.add({static_cast<std::uint8_t>(kRecordValues)});
            break;
        case 'R':
            out.add({static_cast<std::uint8_t>(base_.left || left_ ? 0 : 1)});
            break;
        case 'D':
            out.add({static_cast<std::uint8_t>(timestamp_)});
            break;
        case 'U':
            out.add({static_cast<std::uint8_t>(status_)});
            break;
        case 'K':
        case 'M':
            out.add({0xFF, 0xFF, static_cast<std::uint8_t>(sensors_ == 22 ? 0xFC : 0xC0)});
            break;
        case 'P':
            out.add({static_cast<std::uint8_t>(timestamp_ | (status_ << 1)), 0x00, 0x01});
            break;
        case 'V':
            out.addText("2.1");
            break;
        default:
            break;
        }
        out.add({0});
    }

    // Lowercase commands are one CR-terminated line; "t w1 w2" sets the period. The reply
    // is the line echoed with CR LF (the facts do not give one; the driver drains it).
    void asciiByte(std::uint8_t b, Emission& out) {
        if (b != '\r') {
            if (line_.size() < 64)
                line_.push_back(static_cast<char>(b));
            return;
        }
        unsigned w1 = 0, w2 = 0;
        if (std::sscanf(line_.c_str(), "t %u %u", &w1, &w2) == 2 && base_.rate_hz <= 0)
            period_s_ = w2 == 0 ? 1.0 / 150.0 : w1 * w2 / 115200.0;
        out.addText(line_ + "\r\n");
        line_.clear();
    }

    std::uint8_t value(int ch, double t) const {
        const auto held = held_.find(ch);
        if (held != held_.end())
            return held->second;
        return static_cast<std::uint8_t>(
            emuRound(1.0 + 253.0 * base_.motion->level(ch, t), 1, 254));
    }

    // The values after the glove's own sensors: what they hold is not known; a constant.
    static constexpr std::uint8_t kUnusedValue = 1;

    // As Shadow Robot's driver reads the real gloves: 24 values a record whatever N said,
    // the sensors first.
    void record(std::uint8_t header, double t, Emission& out) {
        std::string truth = "glove";
        out.add({header});
        for (int ch = 0; ch < kRecordValues; ++ch) {
            const std::uint8_t v = ch < sensors_ ? value(ch, t) : kUnusedValue;
            out.add({v});
            truth += " " + std::to_string(v);
        }
        if (timestamp_) {
            // The manual's form (quoted in ViSTA's CyberGlove transcoder): the 32-bit timer
            // at 8.68048 us a count, a mask 1xxxDCBA whose bit i says byte i+1 is 0, then
            // the 4 bytes least significant first, a 0 byte sent as 1.
            const auto count = static_cast<std::uint32_t>(
                static_cast<std::uint64_t>(t / 8.68048e-6) & 0xFFFF'FFFFull);
            std::uint8_t mask = 0x80;
            std::uint8_t bytes[4];
            for (int i = 0; i < 4; ++i) {
                bytes[i] = static_cast<std::uint8_t>(count >> (8 * i));
                if (bytes[i] == 0) {
                    mask = static_cast<std::uint8_t>(mask | (1 << i));
                    bytes[i] = 1;
                }
            }
            out.add({mask, bytes[0], bytes[1], bytes[2], bytes[3]});
            truth += " stamp=" + std::to_string(count);
        }
        if (status_)
            out.add({0x83}); // bit 7 always set (manual p. 41 via ViSTA), glove in, switch on
        if (pending_error_) {
            out.add({'e', static_cast<std::uint8_t>(pending_error_)});
            truth = pending_error_ == 's' ? "glove-error sample" : "glove-error unplugged";
            pending_error_ = 0;
        }
        out.add({0});
        out.truth.push_back(truth);
    }

    static constexpr int kRecordValues = 24;

    DeviceOptions base_;
    int sensors_;
    std::string name_;
    bool left_ = false;
    bool streaming_ = false;
    bool timestamp_ = false;
    bool status_ = false;
    double period_s_ = 0.01;
    double next_due_ = 0.0;
    std::vector<std::uint8_t> command_;
    std::string line_;
    std::map<int, std::uint8_t> held_;
    char pending_error_ = 0;
};

} // namespace

std::unique_ptr<EmulatedDevice> makeCyberGlove(const DeviceOptions& base, CyberGloveOptions o) {
    return std::make_unique<CyberGloveEmu>(base, o);
}

bool parseIndexValue(const std::vector<std::string>& words, int& index, long& value) {
    try {
        std::size_t used = 0;
        index = std::stoi(words.at(1), &used);
        if (used != words[1].size())
            return false;
        value = std::stol(words.at(2), &used);
        return used == words[2].size();
    } catch (const std::exception&) {
        return false;
    }
}

} // namespace handd::fake
