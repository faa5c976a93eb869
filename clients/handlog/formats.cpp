// Canonical JSON lines and the CSV table of frames.
#include "clients/handlog/formats.hpp"

#include <algorithm>
#include <string_view>

#include "clients/handlog/json/frame_json.hpp"
#include "handd/hands.hpp"
#include "wire/enum_name.hpp"

namespace handd::handlog {

std::string jsonLine(const google::protobuf::Message& message) {
    std::string out;
    appendJsonLine(message, out);
    return out;
}

CsvTable::CsvTable(const v1::Welcome& welcome) {
    const int hands = client::handCount(welcome);
    for (int h = 0; h < hands; ++h)
        sensors_.push_back(client::handModel(welcome, h).sensors_size());
    object_cells_ = hands > 1 ? 9 : 8;
    for (const auto& o : welcome.scene().objects()) {
        column_of_.emplace(o.id(), object_ids_.size());
        object_ids_.push_back(o.id());
    }
}

namespace {

// The empty cells of `n` objects, `cells` each.
void emptyObjects(std::size_t n, std::size_t cells, std::ostream& out) {
    static const std::string kCommas(9 * 256, ',');
    for (n *= cells; n > 0;) {
        const std::size_t now = std::min(n, kCommas.size());
        out.write(kCommas.data(), static_cast<std::streamsize>(now));
        n -= now;
    }
}

void sensorColumns(const char* prefix, int sensors, std::ostream& out) {
    for (int i = 0; i < sensors; ++i)
        for (const char* c : {"state", "transition", "object", "mu", "penetration"})
            out << ',' << prefix << 's' << i << '_' << c;
}

void sensorCells(const google::protobuf::RepeatedPtrField<v1::SensorFrame>& sensors, int n,
                 std::ostream& out) {
    for (int i = 0; i < n; ++i) {
        if (i >= sensors.size()) {
            out << ",,,,,";
            continue;
        }
        const auto& s = sensors[i];
        out << ',' << wire::enumWord(v1::SensorState_Name(s.state()), "SENSOR_STATE_") << ','
            << wire::enumWord(v1::Transition_Name(s.transition()), "TRANSITION_") << ','
            << s.object_id() << ',' << s.mu() << ',' << s.residual_penetration();
    }
}

} // namespace

void CsvTable::header(std::ostream& out) const {
    out << "seq,tick,time_s,tick_monotonic_ns,glove_age_ns,tracker_age_ns";
    sensorColumns("", sensors_[0], out);
    for (std::size_t h = 1; h < sensors_.size(); ++h) {
        const std::string prefix = "h" + std::to_string(h) + "_";
        out << ',' << prefix << "glove_age_ns," << prefix << "tracker_age_ns";
        sensorColumns(prefix.c_str(), sensors_[h], out);
    }
    for (int id : object_ids_) {
        for (const char* c : {"x", "y", "z", "qw", "qx", "qy", "qz", "grasp"})
            out << ",o" << id << "_" << c;
        if (object_cells_ > 8)
            out << ",o" << id << "_hand";
    }
    out << ",objects_scope\n";
}

void CsvTable::row(const v1::Frame& f, std::ostream& out) {
    out << f.seq() << ',' << f.tick() << ',' << f.time_s() << ',' << f.tick_monotonic_ns() << ','
        << f.glove().age_ns() << ',' << f.tracker().age_ns();
    sensorCells(f.sensors(), sensors_[0], out);
    // Hand 1 on: from `hands` (the top level is hand 0's); a frame without them leaves them empty.
    for (std::size_t h = 1; h < sensors_.size(); ++h) {
        const int n = sensors_[h];
        if (static_cast<int>(h) >= std::min(f.hands_size(), client::kMaxHands)) {
            out << ",,";
            for (int i = 0; i < n; ++i)
                out << ",,,,,";
            continue;
        }
        const v1::HandFrame& hand = f.hands(static_cast<int>(h));
        out << ',' << hand.glove().age_ns() << ',' << hand.tracker().age_ns();
        sensorCells(hand.sensors(), n, out);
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
        emptyObjects(column - next, object_cells_, out);
        next = column + 1;
        const auto& p = o->world_from_object().position();
        const auto& q = o->world_from_object().orientation();
        out << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << q.w() << ',' << q.x() << ','
            << q.y() << ',' << q.z() << ','
            << wire::enumWord(v1::GraspState_Name(o->grasp()), "GRASP_STATE_");
        if (object_cells_ > 8)
            out << ',' << o->hand();
    }
    emptyObjects(object_ids_.size() - next, object_cells_, out);
    out << (f.objects_scope() == v1::OBJECTS_SCOPE_CHANGED ? ",changed\n" : ",complete\n");
}

} // namespace handd::handlog
