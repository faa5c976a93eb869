// Canonical JSON lines and the CSV table of frames.
#include "clients/handlog/formats.hpp"

#include <algorithm>
#include <string_view>

#include "clients/handlog/json/frame_json.hpp"
#include "wire/enum_name.hpp"

namespace handd::handlog {

std::string jsonLine(const google::protobuf::Message& message) {
    std::string out;
    appendJsonLine(message, out);
    return out;
}

CsvTable::CsvTable(const v1::Welcome& welcome)
    : sensors_(welcome.hand().sensors_size()) {
    for (const auto& o : welcome.scene().objects()) {
        column_of_.emplace(o.id(), object_ids_.size());
        object_ids_.push_back(o.id());
    }
}

namespace {

// The eight empty cells of `n` objects.
void emptyObjects(std::size_t n, std::ostream& out) {
    static const std::string kCommas(8 * 256, ',');
    for (n *= 8; n > 0;) {
        const std::size_t now = std::min(n, kCommas.size());
        out.write(kCommas.data(), static_cast<std::streamsize>(now));
        n -= now;
    }
}

} // namespace

void CsvTable::header(std::ostream& out) const {
    out << "seq,tick,time_s,tick_monotonic_ns,glove_age_ns,tracker_age_ns";
    for (int i = 0; i < sensors_; ++i)
        out << ",s" << i << "_state,s" << i << "_transition,s" << i << "_object,s" << i << "_mu,s"
            << i << "_penetration";
    for (int id : object_ids_)
        for (const char* c : {"x", "y", "z", "qw", "qx", "qy", "qz", "grasp"})
            out << ",o" << id << "_" << c;
    out << ",objects_scope\n";
}

void CsvTable::row(const v1::Frame& f, std::ostream& out) {
    out << f.seq() << ',' << f.tick() << ',' << f.time_s() << ',' << f.tick_monotonic_ns() << ','
        << f.glove().age_ns() << ',' << f.tracker().age_ns();
    for (int i = 0; i < sensors_; ++i) {
        if (i >= f.sensors_size()) {
            out << ",,,,,";
            continue;
        }
        const auto& s = f.sensors(i);
        out << ',' << wire::enumWord(v1::SensorState_Name(s.state()), "SENSOR_STATE_") << ','
            << wire::enumWord(v1::Transition_Name(s.transition()), "TRANSITION_") << ','
            << s.object_id() << ',' << s.mu() << ',' << s.residual_penetration();
    }
    // The objects carried, in column order: a 10,000-object scene of which one moves costs
    // one object's cells, not a search per column.
    carried_.clear();
    for (const auto& o : f.objects())
        if (const auto it = column_of_.find(o.id()); it != column_of_.end())
            carried_.emplace_back(it->second, &o);
    std::stable_sort(carried_.begin(), carried_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::size_t next = 0;
    for (const auto& [column, o] : carried_) {
        if (column < next)
            continue; // the same object twice: its first
        emptyObjects(column - next, out);
        next = column + 1;
        const auto& p = o->world_from_object().position();
        const auto& q = o->world_from_object().orientation();
        out << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << q.w() << ',' << q.x() << ','
            << q.y() << ',' << q.z() << ','
            << wire::enumWord(v1::GraspState_Name(o->grasp()), "GRASP_STATE_");
    }
    emptyObjects(object_ids_.size() - next, out);
    out << (f.objects_scope() == v1::OBJECTS_SCOPE_CHANGED ? ",changed\n" : ",complete\n");
}

} // namespace handd::handlog
