// A spatial hash of the objects' centres, kept up to date as they move: large scenes' queries.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "model/shape.hpp"

namespace handd::model {

// Each object sits in the cell of its centre, or, when its bound is larger than a cell or its
// centre is far or not finite, on a list every query visits. A query visits every object whose
// centre lies in the box about a sphere grown by the largest bound in the cells: a superset of
// the objects whose bounding sphere meets the sphere, which the caller tests exactly. Sized once
// by build(); update() and visit() allocate nothing.
class ObjectGrid {
public:
    static constexpr double kCell = 0.1; // m: a hand's reach spans a few cells

    bool built() const { return !next_.empty(); }
    void build(std::span<const Object> objects, std::span<const double> bounds);
    // Object o is now at `position` (its bound unchanged).
    void update(int o, const Vec3& position);

    // Calls f(o) once for each object that may lie within `radius` of `centre` (radius >= 0,
    // finite): those in the cells near it, and every object on the list.
    template <typename F> void visit(const Vec3& centre, double radius, F&& f) const {
        for (int i = 0; i < always_count_; ++i) {
            f(always_[static_cast<std::size_t>(i)]);
        }
        const double half = radius + largest_bound_;
        std::array<std::int32_t, 3> lo{};
        std::array<std::int32_t, 3> hi{};
        for (int a = 0; a < 3; ++a) {
            if (!cellRange(centre[a] - half, centre[a] + half, lo_[a], hi_[a], lo[a], hi[a])) {
                return;
            }
        }
        for (std::int32_t x = lo[0]; x <= hi[0]; ++x) {
            for (std::int32_t y = lo[1]; y <= hi[1]; ++y) {
                for (std::int32_t z = lo[2]; z <= hi[2]; ++z) {
                    const Cell cell{x, y, z};
                    for (int o = head_[bucket(cell)]; o >= 0;
                         o = next_[static_cast<std::size_t>(o)]) {
                        if (cell_[static_cast<std::size_t>(o)] == cell) {
                            f(o);
                        }
                    }
                }
            }
        }
    }

private:
    using Cell = std::array<std::int32_t, 3>;
    static constexpr int kNone = -1;

    std::size_t bucket(const Cell& c) const;
    // The cells [lo, hi] of the interval [a, b] within the occupied range [min, max]; false
    // when they do not meet.
    static bool cellRange(double a, double b, std::int32_t min, std::int32_t max, std::int32_t& lo,
                          std::int32_t& hi);
    bool place(int o, const Vec3& position); // false: the object belongs on the list
    void link(int o);
    void unlink(int o);

    std::vector<double> bounds_;
    std::vector<int> head_;            // per bucket: the first object, kNone
    std::vector<int> next_;            // per object, in its bucket's chain
    std::vector<int> prev_;            // per object, kNone: first in its chain
    std::vector<Cell> cell_;           // per object
    std::vector<std::uint8_t> listed_; // per object: on the list rather than in a cell
    std::vector<int> always_;          // the list: always_[0, always_count_)
    std::vector<int> always_at_;       // per object: its index in always_
    int always_count_ = 0;
    double largest_bound_ = 0.0; // of the objects that may be in cells
    Cell lo_{0, 0, 0};           // the cells ever occupied, per axis (grows only)
    Cell hi_{-1, -1, -1};
};

} // namespace handd::model
