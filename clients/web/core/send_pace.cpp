// A WebSocket's messages on their way: counted off as TCP acknowledges them.
#include "clients/web/core/send_pace.hpp"

#include <algorithm>

namespace handd::web {

bool SendPace::mayWrite(std::uint64_t acked, std::int64_t acked_at_ns) {
    std::uint32_t done = 0;
    while (done < count_ && sent_[done].end <= acked)
        ++done;
    if (done > 0) {
        // The newest acknowledged says how long the link took; the others came with it.
        const Sent& newest = sent_[done - 1];
        // (The kernel's ack time is in jiffies: it may round to before the write.)
        watch_.read(newest.at_ns, newest.ahead, newest.window, kMaxOnTheirWay,
                    std::max(acked_at_ns, newest.at_ns));
        for (std::uint32_t i = done; i < count_; ++i)
            sent_[i - done] = sent_[i];
        count_ -= done;
    }
    return count_ < window();
}

void SendPace::wrote(std::uint64_t end, std::int64_t at_ns) {
    if (count_ == kMaxOnTheirWay) // never: mayWrite said there was room
        return;
    sent_[count_] = Sent{end, at_ns, count_, window()};
    ++count_;
}

} // namespace handd::web
