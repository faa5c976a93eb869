// Fuzz target: the server's reading of client bytes. Framing (in chunks, as reads deliver
// them), parsing and the checks of Hello, Ping and Control a session makes before acting,
// then the objects of a LoadScene through the runtime's conversion: anything accepted is
// within the protocol's bounds.
#include <algorithm>
#include <cstdint>

#include "daemon/server/client_input.hpp"
#include "daemon/server/subscription.hpp"
#include "messages/convert.hpp"
#include "model/bounds.hpp"
#include "tests/fuzz/fuzz_check.hpp"
#include "wire/framing.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace handd;
    using server::ClientInput;
    if (size < 1)
        return 0;
    const std::size_t chunk = 1 + data[0] % 97; // the first byte: how reads cut the stream
    const std::size_t limit = 64 * 1024;
    wire::DelimitedReader reader(limit);
    bool hello_seen = false;
    for (std::size_t at = 1; at < size; at += chunk) {
        reader.append(reinterpret_cast<const char*>(data) + at, std::min(chunk, size - at));
        for (;;) {
            std::string_view message;
            const auto status = reader.next(message);
            if (status == wire::ReadStatus::NeedMore)
                break;
            if (status != wire::ReadStatus::Message) {
                const auto in = server::framingError(status, reader.declaredLength(), limit);
                fuzz::require(in.kind == ClientInput::Kind::Refused);
                return 0; // the session says Goodbye and reads no more
            }
            fuzz::require(message.size() <= limit);
            const ClientInput in = server::decodeClientMessage(message, hello_seen);
            switch (in.kind) {
            case ClientInput::Kind::Refused:
                return 0;
            case ClientInput::Kind::Hello: {
                fuzz::require(!hello_seen && in.message.hello().protocol_major() == 1);
                fuzz::require(in.message.hello().client_name().size() <= server::kMaxClientName);
                const auto sub = server::fromHello(in.message.hello().subscription());
                fuzz::require(sub.decimation >= 1 && sub.decimation <= server::kMaxDecimation);
                fuzz::require((sub.contents & ~server::kAllContents) == 0 && sub.contents != 0);
                fuzz::require(!sub.paced || (!sub.every_frame && !sub.no_frames));
                hello_seen = true;
                break;
            }
            case ClientInput::Kind::FrameRead:
                fuzz::require(hello_seen && in.message.has_frame_read());
                break;
            case ClientInput::Kind::SceneRequest:
                fuzz::require(hello_seen && in.message.has_scene_request());
                break;
            case ClientInput::Kind::Control: {
                fuzz::require(hello_seen);
                const auto& control = in.message.control();
                if (!in.reply_error.empty() || !control.has_load_scene())
                    break;
                fuzz::require(control.load_scene().objects_size() <= server::kMaxSceneObjects);
                for (const auto& o : control.load_scene().objects()) {
                    std::string error;
                    const auto object = messages::objectFromProto(o, error);
                    fuzz::require(object.has_value() != !error.empty());
                    if (object)
                        fuzz::require(model::bounds::objectProblem(*object).empty());
                }
                break;
            }
            case ClientInput::Kind::Ping:
            case ClientInput::Kind::Ignored:
                break;
            }
        }
    }
    return 0;
}
